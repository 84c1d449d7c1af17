"""The options beyond the paper, shared by rhtn run and rhtn sweep."""

import argparse

from rhtn.cli.options import add_beyond_paper_options


def parse(*argv):
    parser = argparse.ArgumentParser()
    add_beyond_paper_options(parser)
    return parser.parse_args(argv)


def test_defaults_leave_the_paper_as_it_is():
    args = parse()
    assert (args.lookahead, args.wind, args.gap, args.energy_directive) == (1, None, None, False)


def test_each_option_is_read():
    args = parse("--lookahead", "3", "--wind", "0.1", "--gap", "0", "--energy-directive")
    assert (args.lookahead, args.wind, args.gap, args.energy_directive) == (3, 0.1, 0, True)
