"""A sound's cepstra, computed once, fed to each PocketSphinx pass over it as its own
front end would have handed them on, so that every pass makes the same features
(and so the same phones, words and scores) as when it was given the sound itself.

The dialog recognizer decodes each piece of a sound up to four times (the word
alignment, the state alignment, the free phone decodings), and each decode ran
PocketSphinx's front end (MFCC) over the same samples again.  The cepstral-mean
pass now logs the cepstra (``mfclogdir``) and each decode is given them
(``Decoder.process_cep``).  Two things about how PocketSphinx 5's acoustic model
(``acmod``) takes frames have to be copied for the features to be the same:

- **The first frames.**  Fed samples, acmod hands its front end's frames on to
  the feature computation at most ``2 * WINDOW + 1`` at a time (the size of its
  cepstrum buffer).  Fed more cepstra than its feature buffer (``2 * WINDOW + 1 +
  pl_window`` frames) holds in the utterance's first call, it writes them in two
  parts and passes "start of utterance" to both, so the second part starts the
  utterance again (the frames between are lost).  The first block is therefore
  ``2 * WINDOW + 1`` frames, as the front end's would be; later blocks may be any
  size (the feature computation and the live normaliser take frames one by one).
- **The last frame.**  Fed samples, ``end_utt`` makes the front end's last
  (partial) frame and flushes the dynamic features' window (the last frame
  repeated ``WINDOW`` times), except when the feature buffer's write position is
  within ``WINDOW + 1`` frames of its end: acmod then drops that frame and the
  flush.  Fed cepstra, ``end_utt`` has no frame to make, so the last frame and its
  repeats are fed with the last step, or left out where PocketSphinx drops them.

The live normaliser's mean is set before every step (:func:`.sphinx._decode`), so
how the frames are grouped between steps does not matter.  Tested against
decoding the samples: the same segments, alignments and scores.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

WINDOW = 3  # frames each side of a frame that its dynamic features use (1s_c_d_dd)


@dataclass(frozen=True)
class Layout:
    """What of a decoder's configuration decides how its frames are taken."""

    frame_size: int  # samples in a frame's window
    frame_shift: int  # samples from one frame to the next
    feature_buffer: int  # acmod's feature buffer, frames

    @classmethod
    def of(cls, config) -> Layout | None:
        """The layout of a decoder's ``config``; None for a front end this module
        does not know (its decodes are given the samples)."""
        if config["feat"] != "1s_c_d_dd" or config["ceplen"] != 13:
            return None
        rate = float(config["samprate"])
        return cls(
            int(float(config["wlen"]) * rate + 0.5),
            int(rate / float(config["frate"]) + 0.5),
            2 * WINDOW + 1 + int(config["pl_window"]),
        )

    def frames(self, samples: int) -> int:
        """Whole frames the front end makes from the first ``samples`` samples."""
        return (
            0 if samples < self.frame_size else 1 + (samples - self.frame_size) // self.frame_shift
        )


def blocks(
    layout: Layout | None, cepstra: np.ndarray, samples: int, step: int
) -> list[list[bytes]] | None:
    """The cepstra of ``samples`` samples (all the frames the front end made from
    them, the partial last one included, as ``float32`` rows) as the blocks to
    feed each step of ``step`` samples: ``process_cep``'s data, one list a step.
    None when the decode must be given the samples instead (an unknown front end,
    a sound shorter than a step, cepstra that do not match the samples)."""
    if layout is None or samples < step or len(cepstra) != layout.frames(samples) + 1:
        return None
    made = len(cepstra) - 1  # by the front end while it was fed; the last at end_utt
    first = 2 * WINDOW + 1
    if layout.frames(step) < first:
        return None
    written = (made - WINDOW) % layout.feature_buffer  # features out before end_utt
    if written + WINDOW + 1 > layout.feature_buffer:
        fed = cepstra[:made]  # PocketSphinx drops the last frame and the flush
    else:
        fed = np.concatenate([cepstra, np.repeat(cepstra[-1:], WINDOW, axis=0)])
    fed = np.ascontiguousarray(fed, dtype=np.float32)
    out = []
    starts = range(0, samples, step)
    for i in starts:
        a = layout.frames(i)
        b = len(fed) if i == starts[-1] else layout.frames(i + step)
        parts = [(a, min(b, first)), (first, b)] if a == 0 else [(a, b)]
        # each block a copy: PocketSphinx normalises the frames it is given in place
        out.append([fed[x:y].tobytes() for x, y in parts if y > x])
    return out
