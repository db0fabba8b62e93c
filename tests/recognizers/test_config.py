import importlib.resources

import pytest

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
    "text, line, words",
    [
        ("begin recognizer x\n  setting a float 0 1\nend\n", 2, "MIN MAX DEFAULT"),
        ("begin recognizer x\n  setting a float 0 1 5\nend\n", 2, "outside"),
        ("begin recognizer x\n  setting a float 0 one 0\nend\n", 2, "bad number"),
        ("begin recognizer x\n  setting a option z y w\nend\n", 2, "not one of its choices"),
        ("begin recognizer x\n  setting a colour red\nend\n", 2, "float, int or option"),
        ("begin recognizer x\n  frobnicate\nend\n", 2, "unknown command"),
        ("begin recognizer x\n  target a\n", 1, "not closed"),
        ("target a\n", 1, "outside"),
        ("# nothing\n", 1, "no 'begin recognizer"),
        ("begin recognizer x\nend\nend\n", 3, "end without begin"),
    ],
)
def test_errors_name_file_and_line(text, line, words):
    with pytest.raises(ConfigError) as info:
        parse_config(text, "bad.config")
    assert str(info.value).startswith(f"bad.config:{line}: error:")
    assert words in str(info.value)


def test_error_messages_carry_no_control_characters():
    with pytest.raises(ConfigError) as info:
        parse_config("begin recognizer x\n  \x1b[31mred\nend\n", "bad.config")
    assert "\x1b" not in str(info.value)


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
