"""The release's one version (trackstab_exact.__version__): printed by ``trackstab --version``,
read by setuptools, and the version of CITATION.cff and of the newest CHANGELOG.md entry."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

import trackstab_exact as ts
from trackstab_exact.cli import main

ROOT = Path(__file__).resolve().parents[2]


def test_version_flag_prints_the_package_version(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0
    assert capsys.readouterr().out == f"trackstab_exact {ts.__version__}\n"


def test_version_flag_of_the_console_entry_point():
    p = subprocess.run([sys.executable, "-m", "trackstab_exact.cli", "--version"], capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0 and p.stdout == f"trackstab_exact {ts.__version__}\n", p.stderr
    assert re.fullmatch(r"\d+\.\d+\.\d+", ts.__version__)


def test_setuptools_reads_the_version_from_the_package():
    tomllib = pytest.importorskip("tomllib")
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert "version" not in project["project"] and project["project"]["dynamic"] == ["version"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "trackstab_exact.version.__version__"}
    from trackstab_exact import version

    assert version.__version__ == ts.__version__
    assert project["project"]["license"] == "MIT" and (ROOT / "LICENSE").is_file()


def test_citation_and_changelog_name_the_version():
    cff = (ROOT / "CITATION.cff").read_text(encoding="utf-8")
    assert re.search(r"^cff-version: 1\.2\.0$", cff, re.M)
    assert re.search(rf"^version: {re.escape(ts.__version__)}$", cff, re.M)
    assert re.search(r"^date-released: \d{4}-\d{2}-\d{2}$", cff, re.M)
    assert "doi: 10.3390/ma17020279" in cff
    entries = re.findall(r"^## (\S+) — (\d{4}-\d{2}-\d{2})$", (ROOT / "CHANGELOG.md").read_text(encoding="utf-8"),
                         re.M)
    assert entries and entries[0][0] == ts.__version__
    assert re.search(rf"^date-released: {entries[0][1]}$", cff, re.M)
