import importlib.resources

import pytest

from soundsync_tui.model.blockparse import parse
from soundsync_tui.recognizers.base import FloatSetting, IntSetting, OptionSetting, RecognizerError
from soundsync_tui.recognizers.config import ConfigError, parse_config

GOOD = """# a comment
begin recognizer demo
    description Finds things in sounds
    setting level float -60 0 -20.5
    help level how loud
    setting hold int 1 10 2
    setting shapes option small small big
    target always pic.png
    begin targets shapes big
        target huge
    end
end
"""


def test_parses_settings_and_targets():
    spec = parse_config(GOOD, "demo.config")
    assert spec.name == "demo"
    assert spec.description == "Finds things in sounds"
    level, hold, shapes = spec.settings
    assert level == FloatSetting("level", -60.0, 0.0, -20.5, "how loud")
    assert hold == IntSetting("hold", 1, 10, 2)
    assert shapes == OptionSetting("shapes", ("small", "big"), "small")
    assert [t.name for t in spec.active_targets()] == ["always"]
    assert spec.targets[0].image == "pic.png"
    assert [t.name for t in spec.active_targets({"shapes": "big"})] == ["always", "huge"]


@pytest.mark.parametrize(
    "text, line, column, words",
    [
        # too few words: the column just past the line's end
        ("begin recognizer x\n  setting a float 0 1\nend\n", 2, 22, "MIN MAX DEFAULT"),
        # a wrong word: its column
        ("begin recognizer x\n  setting a float 0 1 5\nend\n", 2, 23, "outside"),
        ("begin recognizer x\n  setting a float 0 one 0\nend\n", 2, 21, "bad number"),
        ("begin recognizer x\n  setting a option z y w\nend\n", 2, 20, "not one of its choices"),
        ("begin recognizer x\n  setting a colour red\nend\n", 2, 13, "float, int or option"),
        ("begin recognizer x\n  frobnicate\nend\n", 2, 3, "unknown command"),
        ("begin recognizer x\n  target a\n", 1, 1, "not closed"),
        ("target a\n", 1, 1, "outside"),
        ("# nothing\n", 1, 1, "no 'begin recognizer"),
        ("begin recognizer x\nend\nend\n", 3, 1, "end without begin"),
        ("begin recognizer x\n\tend\n  end\n", 3, 3, "end without begin"),
        ("begin recognizer x y\nend\n", 1, 20, "begin recognizer NAME"),
        ("begin recognizer\nend\n", 1, 17, "begin recognizer NAME"),
        ("begin recognizer x\n  begin sounds a b\n  end\nend\n", 2, 9, "unexpected block"),
        ("begin\nend\n", 1, 1, "without a block name"),
        ("begin recognizer x\n  target a b c\nend\n", 2, 14, "target NAME [IMAGE]"),
        (
            "begin recognizer x\n  setting a int 0 1 0\n  setting a int 0 2 0\nend\n",
            3,
            11,
            "declared twice",
        ),
        (  # the value is not one of the option's
            "begin recognizer x\n  setting s option a a b\n  begin targets s c\n  end\nend\n",
            3,
            19,
            "not an option value",
        ),
        (  # the setting is not an option
            "begin recognizer x\n  setting s int 0 1 0\n  begin targets s c\n  end\nend\n",
            3,
            17,
            "not an option value",
        ),
    ],
)
def test_errors_name_file_line_and_column(text, line, column, words):
    with pytest.raises(ConfigError) as info:
        parse_config(text, "bad.config")
    assert str(info.value).startswith(f"bad.config:{line}:{column}: error:")
    assert (info.value.line, info.value.column) == (line, column)
    assert words in str(info.value)


@pytest.mark.parametrize("space", ["\u00a0", "\u2003"], ids=["nbsp", "em-space"])
def test_a_unicode_space_inside_a_word_is_read_as_the_model_reads_it(space):
    """The model splits words on spaces and tabs only (FORMAT-NOTES §1): a
    non-breaking or em space is part of the word, as ``str.split`` would not have it."""
    text = (
        "begin recognizer x\n"
        f"    description loud{space}ness picks a shape\n"
        "    setting shapes option a a b\n"
        f"    help shapes the{space}set\n"
        f"    target mouth{space}open pic.png\n"
        f"    begin targets shapes b{space}c\n"
        "    end\n"
        "end\n"
    )
    tokens = [line.tokens for line in parse(text).lines()]
    assert tokens[4] == ["target", f"mouth{space}open", "pic.png"]
    with pytest.raises(ConfigError) as info:
        parse_config(text, "space.config")
    # one word "b<space>c", not the option value "b" with an extra word
    assert "targets block names shapes b" in info.value.message
    assert (info.value.line, info.value.column) == (6, 26)
    spec = parse_config(text.replace(f"    begin targets shapes b{space}c\n    end\n", ""))
    assert [(t.name, t.image) for t in spec.targets] == [(f"mouth{space}open", "pic.png")]
    assert spec.description == f"loud{space}ness picks a shape"
    assert spec.settings[0].help == f"the{space}set"
    # a space inside the command word makes it another word altogether
    with pytest.raises(ConfigError, match="unknown command") as info:
        parse_config(f"begin recognizer x\n  target{space}a\nend\n", "space.config")
    assert (info.value.line, info.value.column) == (2, 3)


def test_error_messages_carry_no_control_characters():
    with pytest.raises(ConfigError) as info:
        parse_config("begin recognizer x\n  \x1b[31mred\nend\n", "bad.config")
    assert "\x1b" not in str(info.value)
    with pytest.raises(ConfigError) as info:
        parse_config("begin recognizer x\n  \u202ered\x9b2J\nend\n", "b\x1b]2;X\x07.config")
    message = str(info.value)
    assert message.isprintable()
    assert message.startswith("b\\x1b]2;X\\x07.config:2:3: error: unknown command")


def test_settings_resolve_from_text_and_reject_bad_values():
    spec = parse_config(GOOD)
    values = spec.resolve({"level": "-3", "hold": "4", "shapes": "big"})
    assert values == {"level": -3.0, "hold": 4, "shapes": "big"}
    with pytest.raises(RecognizerError) as info:
        spec.resolve({"level": "5", "hold": "2.5", "shapes": "odd", "colour": "red"})
    message = str(info.value)
    assert "between -60 and 0" in message
    assert "whole number" in message
    assert "small, big" in message
    assert "no setting 'colour'" in message


@pytest.mark.parametrize("name", ["volume", "phoneme", "dialog", "onset"])
def test_builtin_configs_are_installed_beside_their_modules(name):
    res = importlib.resources.files("soundsync_tui.recognizers") / f"{name}.config"
    spec = parse_config(res.read_text(encoding="utf-8"), name)
    assert spec.name == name
    assert spec.active_targets()
    for setting in spec.settings:
        assert setting.parse(setting.format(setting.default)) == setting.default
