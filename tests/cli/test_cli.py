"""The command-line dispatcher."""

import subprocess
import sys

from rhtn.cli import main


def test_no_subcommand_prints_help_and_exits_2(capsys):
    assert main([]) == 2
    assert "COMMAND" in capsys.readouterr().out


def test_unknown_subcommand_is_one_line_and_status_2():
    proc = subprocess.run([sys.executable, "-m", "rhtn", "fly"], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0 and "invalid choice: 'fly'" in proc.stderr


def test_version():
    proc = subprocess.run([sys.executable, "-m", "rhtn", "--version"], capture_output=True,
                          text=True)
    assert proc.stdout.startswith("rhtn ")
