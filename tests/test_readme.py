"""The promises of the documentation are executed: README's Python blocks, the doctests of
``src/`` and the docstrings' parameter lists (examples/ run in tests/test_examples.py)."""

from __future__ import annotations

import doctest
import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import pytest

import uph

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"

_BLOCK = re.compile(r"^```python[^\n]*\n(.*?)^```", re.S | re.M)


def python_blocks(text: str) -> list[str]:
    """The ```python blocks of a Markdown text, in order."""
    return [m.group(1) for m in _BLOCK.finditer(text)]


def test_readme_has_python_blocks():
    assert len(python_blocks(README.read_text(encoding="utf-8"))) >= 2


def test_readme_python_blocks_run_as_written(tmp_path, monkeypatch):
    """Pasted one after another into one interpreter, in an empty directory."""
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {"__name__": "__readme__"}
    for i, block in enumerate(python_blocks(README.read_text(encoding="utf-8")), start=1):
        code = compile(block, f"README.md python block {i}", "exec")
        exec(code, namespace)  # noqa: S102 - the README is ours


# ------------------------------------------------------------------------------ doctest


def uph_modules() -> list[str]:
    """Every module of the package (an optional dependency missing: skipped by the tests)."""
    names = ["uph"]
    for info in pkgutil.walk_packages(uph.__path__, prefix="uph."):
        if info.name.endswith("__main__"):
            continue
        names.append(info.name)
    return sorted(names)


def _import(name: str):
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:  # an optional extra (gymnasium, control, dask)
        if exc.name and not exc.name.startswith("uph"):
            pytest.skip(f"{name} needs {exc.name}")
        raise


@pytest.mark.parametrize("name", uph_modules())
def test_doctests(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    module = _import(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(module, name):
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} doctest(s) of {name} failed (output above)"


def test_doctests_exist():
    """The package root and the public layers carry runnable examples."""
    finder = doctest.DocTestFinder(exclude_empty=True)
    n = sum(len(t.examples) for name in uph_modules() if name in (
        "uph", "uph.report", "uph.report.kit", "uph.analysis.runmetrics", "uph.progress")
        for t in finder.find(importlib.import_module(name)))
    assert n >= 10


# ---------------------------------------------------------------------- docstring check

_SECTION = re.compile(r"^\s*(Parameters|Attributes)\s*\n\s*-{3,}\s*\n(.*?)(?=^\s*\S[^\n]*\n\s*-{3,}"
                      r"\s*$|\Z)", re.S | re.M)
_NAMES = re.compile(r"^\s*(\*{0,2}[A-Za-z_][\w]*(?:\s*,\s*\*{0,2}[A-Za-z_]\w*)*)\s*(?::|$)",
                    re.M)


def documented_parameters(doc: str) -> set[str]:
    """Names listed in the numpy-style ``Parameters`` section of a docstring.

    >>> sorted(documented_parameters('''x.
    ...
    ... Parameters
    ... ----------
    ... a, b : float
    ...     Two.
    ... c
    ...     Three.
    ... '''))
    ['a', 'b', 'c']
    """
    out: set[str] = set()
    for m in _SECTION.finditer(inspect.cleandoc(doc)):
        if m.group(1) != "Parameters":
            continue
        indent = None
        for line in m.group(2).splitlines():
            if not line.strip():
                continue
            lead = len(line) - len(line.lstrip())
            if indent is None:
                indent = lead
            if lead != indent:
                continue
            nm = _NAMES.match(line)
            if nm:
                out |= {n.strip().lstrip("*") for n in nm.group(1).split(",")}
    return out


def _public_functions(module):
    """(qualified name, function) of every public function and method defined in ``module``."""
    for name, obj in vars(module).items():
        if name.startswith("_"):
            continue
        fn = getattr(obj, "py_func", obj)  # a numba kernel: its Python source
        if inspect.isfunction(fn) and fn.__module__ == module.__name__:
            yield f"{module.__name__}.{name}", fn
        elif inspect.isclass(obj) and obj.__module__ == module.__name__:
            for mname, member in vars(obj).items():
                if mname.startswith("_"):
                    continue
                if isinstance(member, (staticmethod, classmethod)):
                    member = member.__func__
                if inspect.isfunction(member):
                    yield f"{module.__name__}.{name}.{mname}", member


def _undocumented(fn) -> list[str]:
    params = [p.name for p in inspect.signature(fn).parameters.values()
              if p.name not in ("self", "cls")]
    if not params:
        return []
    doc = inspect.getdoc(fn) or ""
    return [p for p in params if p not in documented_parameters(doc)]


def test_every_public_function_names_its_parameters_in_its_docstring():
    offenders = []
    for name in uph_modules():
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name and not exc.name.startswith("uph"):
                continue
            raise
        for qual, fn in _public_functions(module):
            missing = _undocumented(fn)
            if missing:
                offenders.append(f"{qual}: {', '.join(missing)}")
    assert not offenders, (f"{len(offenders)} public function(s) do not name these parameters "
                           "in a numpy-style 'Parameters' section:\n  " + "\n  ".join(offenders))


# ------------------------------------------------------------------- erratum codes

_CODE = re.compile(r"\bE-[A-Z]\d*\b|notes (?:§)?2\.[A-Z]\b")


def _defined_codes(model_md: str) -> set[str]:
    table = model_md.split('<a id="codes"></a>', 1)[1]
    out: set[str] = set()
    for line in table.splitlines():
        if line.startswith("| ") and not line.startswith("| code"):
            out |= {c.replace("§", "") for c in _CODE.findall(line.split("|")[1])}
    return out


def test_every_erratum_code_cited_is_defined_in_docs_model_md():
    model_md = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    defined = _defined_codes(model_md)
    texts = {"docs/model.md": model_md.split('<a id="codes"></a>', 1)[0],
             "README.md": README.read_text(encoding="utf-8")}
    texts |= {str(p.relative_to(ROOT)): p.read_text(encoding="utf-8")
              for p in sorted((ROOT / "src").rglob("*.py"))}
    cited: dict[str, set[str]] = {}
    for where, text in texts.items():
        for code in _CODE.findall(text):
            code = code.replace("§", "")
            cited.setdefault(code, set()).add(where)
    # a range "E-C1 … E-C5" cites the codes between
    undefined = {c: sorted(w) for c, w in cited.items() if c not in defined}
    assert not undefined, f"codes cited but not defined in docs/model.md §4: {undefined}"
    assert {"E-A1", "E-F10", "E-I", "notes 2.K"} <= defined


# ----------------------------------------------------------------- the package root


def _fresh(code: str) -> str:
    import os
    import subprocess
    import sys

    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), env.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                          text=True, env=env).stdout


def test_import_uph_is_lazy_and_keeps_its_promises():
    out = _fresh(
        "import sys, uph\n"
        "heavy = [m for m in ('dask', 'distributed', 'matplotlib', 'uph.analysis',"
        " 'uph.report', 'uph.studies') if m in sys.modules]\n"
        "print(heavy)\n"
        "print(uph.analysis.metrics.__name__, uph.report.make_figures.__name__,"
        " uph.studies.__name__, uph.compare.compare.__name__)\n"
        "print('dask' in sys.modules)\n"
        "try:\n    uph.nothing\nexcept AttributeError as e:\n    print(e)\n")
    lines = out.splitlines()
    assert lines[0] == "[]"
    assert lines[1] == "metrics make_figures uph.studies compare"
    assert lines[2] == "False"  # uph.studies names its submodules; Dask only when used
    assert "has no attribute 'nothing'" in lines[3]


def test_no_import_circles_of_issue_11():
    out = _fresh("import sys, uph.studies.summary\nprint('uph.studies.sweep' in sys.modules)")
    assert out.strip() == "False"
    offenders = [str(p.relative_to(ROOT)) for p in (ROOT / "src" / "uph").rglob("*.py")
                 if p.name != "__init__.py" or p.parent.name != "uph"
                 if "from uph import __version__" in p.read_text(encoding="utf-8")]
    assert not offenders  # the version comes from the leaf uph._version
