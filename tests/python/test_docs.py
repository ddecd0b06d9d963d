"""docs/python.md runs as written: every >>> example prints what the page says (doctest), and
the matplotlib script makes its figure."""
import doctest
import os
import re
import subprocess
import sys

import pytest

from conftest import MODELS, SOURCE

PAGE = os.path.join(SOURCE, "docs", "python.md")


@pytest.fixture
def checkout(tmp_path, monkeypatch):
    """A folder laid out like the repository's root, as the page's examples assume."""
    os.symlink(MODELS, tmp_path / "models")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_every_example_prints_what_the_page_says(checkout):
    failed, attempted = doctest.testfile(
        PAGE, module_relative=False, report=True,
        optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert attempted > 30
    assert failed == 0, f"{failed} of {attempted} examples of {PAGE} print something else"
    assert (checkout / "equilibrated.nmcb").is_file()


def test_the_figure_script_makes_the_figure(checkout):
    text = open(PAGE).read()
    scripts = [b for b in re.findall(r"```python\n(.*?)```", text, re.S) if ">>>" not in b]
    assert len(scripts) == 1 and "savefig" in scripts[0]
    script = checkout / "figure.py"
    script.write_text(scripts[0])
    subprocess.run([sys.executable, str(script)], check=True, timeout=120)
    import matplotlib.image

    picture = matplotlib.image.imread(str(checkout / "python-tutorial.png"))
    assert picture.shape[:2] == (420, 1100)
