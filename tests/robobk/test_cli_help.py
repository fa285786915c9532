"""Every command's --help is plain text: the descriptions are docstrings, their reST markup
(``:class:`...```, double back-quotes) is stripped for the terminal."""

from __future__ import annotations

import argparse

from robobk.cli import build_parser


def _parsers(parser, prefix="robobk"):
    yield prefix, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, child in action.choices.items():
                yield from _parsers(child, f"{prefix} {name}")


def test_no_help_text_shows_rest_markup():
    seen = 0
    for name, parser in _parsers(build_parser()):
        text = parser.format_help()
        for mark in ("``", ":class:", ":func:", ":mod:", ":data:", ":meth:"):
            assert mark not in text, (name, mark, text)
        seen += 1
    assert seen > 15                      # every command and sub-command was looked at
