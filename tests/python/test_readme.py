"""The fmpy example of the README runs as written and prints a CoM past the first steps."""

import contextlib
import io
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_readme_fmpy_example_runs(fmu, monkeypatch):
    text = pathlib.Path(ROOT, "README.md").read_text(encoding="utf-8")
    section = text.split("### Stepping the FMU from fmpy", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.DOTALL).group(1)
    assert len(code.strip().splitlines()) <= 12, "the README promises about ten lines"
    monkeypatch.chdir(ROOT)
    code = code.replace("'target/fmu/MultiContactCoM.fmu'", repr(str(fmu.path)))
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})  # noqa: S102 - the README's own example
    printed = out.getvalue()
    numbers = [float(x) for x in re.findall(r"-?\d+\.\d+(?:e-?\d+)?", printed)]
    # After 10 s of the default plan the CoM has walked forward (5 steps of 0.25 m started).
    assert numbers and numbers[0] > 0.5, printed
