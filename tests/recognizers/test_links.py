import pytest

from soundsync_tui.model import Link, SetRecognizerConfig, dump, parse_keyset, parse_track
from soundsync_tui.recognizers.links import (
    NotLinked,
    check_links,
    merge_links,
    parse_link,
    uninstalled,
)
from soundsync_tui.recognizers.registry import Registry

VOLUME_LINKS = [
    Link("closed", "head", "closed"),
    Link("half", "head", "open"),
    Link("extreme", "head", "wide"),
]


def test_complete_links_pass(keyset):
    check = check_links(Registry().spec("volume"), VOLUME_LINKS, keyset.sets)
    assert check.ok and not check.missing and not check.warnings


def test_missing_links_are_named_and_refused(keyset):
    check = check_links(Registry().spec("volume"), VOLUME_LINKS[:1], keyset.sets)
    assert check.missing == ["half", "extreme"]
    assert not check.ok
    with pytest.raises(NotLinked) as info:
        check.raise_for_errors()
    assert "not linked: half, extreme" in str(info.value)


def test_links_to_missing_keysets_or_keys_are_errors(keyset):
    links = [
        Link("closed", "jaw", "closed"),
        Link("half", "head", "ajar"),
        Link("extreme", "head", "wide"),
        Link("shout", "head", "wide"),
    ]
    check = check_links(Registry().spec("volume"), links, keyset.sets)
    text = " | ".join(check.errors)
    assert "keyset 'jaw'" in text and "keysets: head, mouth, foot" in text
    assert "no key 'ajar'" in text and "keys: open, closed, wide" in text
    assert check.warnings and "no target 'shout'" in check.warnings[0]


def test_targets_follow_the_shape_set_option(keyset):
    spec = Registry().spec("phoneme")
    rhubarb = [Link(t, "mouth", t) for t in "ABCDEFGHX"]
    assert check_links(spec, rhubarb, keyset.sets).ok
    check = check_links(spec, rhubarb, keyset.sets, {"shapes": "preston"})
    assert "AI" in check.missing and "MBP" in check.missing


def test_command_line_links_override_file_links():
    assert parse_link("extreme=head.wide") == Link("extreme", "head", "wide")
    for bad in ["extreme", "extreme=head", "=head.wide", "extreme=.wide"]:
        with pytest.raises(ValueError):
            parse_link(bad)
    merged = merge_links(VOLUME_LINKS, [Link("half", "head", "closed")])
    assert Link("half", "head", "closed") in merged and len(merged) == 3


def test_links_round_trip_through_keyset_and_track_files(keyset):
    SetRecognizerConfig(keyset, "volume", {"half_db": "-20"}, VOLUME_LINKS).apply()
    again = parse_keyset(dump(keyset.doc), "again.keyset")
    config = again.recognizers[0]
    assert config.name == "volume"
    assert config.settings == {"half_db": "-20"}
    assert config.links == VOLUME_LINKS
    assert check_links(Registry().spec("volume"), config.links, again.sets, config.settings).ok
    track = parse_track("fps 24\n")
    SetRecognizerConfig(track, "volume", {"half_db": "-20"}, VOLUME_LINKS).apply()
    assert parse_track(dump(track.doc)).recognizers[0].links == VOLUME_LINKS


def test_uninstalled_recognizers_are_kept_and_reported():
    text = "fps 24\nbegin recognizer lipsinc\n    set x 1\n    link a head open\nend\n"
    track = parse_track(text, "shot.track")
    warnings = uninstalled(track.recognizers, Registry(), "shot.track")
    assert len(warnings) == 1
    assert warnings[0].startswith("shot.track:2: warning: recognizer 'lipsinc' is not installed")
    assert "installed: dialog, onset, phoneme, volume" in warnings[0]
    assert dump(track.doc) == text
