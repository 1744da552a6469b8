"""The package's compiled functions: numba's ``njit``, cached under a key of the sources they read.

numba keys the on-disk cache of a function on the source file that defines it. The compiled
scheme calls the damper models' laws, which live in other files; after an edit of a model
alone numba would load a scheme compiled with the old law. :func:`jit` therefore caches every
compiled function of the package in one folder named for the SHA-256 of the sources compiled
code can read (:func:`compiled_sources`: the files that define compiled functions and every
package file they import): an edit of any of them starts a fresh folder, so the cache never
mixes code compiled from two versions, and an edit of any other file (a platform's Python,
results, the study layer) compiles nothing. The folder lies under
``NUMBA_CACHE_DIR`` (the Makefile sets it to the checkout's ``.numba_cache``); unset, under a
source checkout's ``.numba_cache`` if there is one, so that the command run directly finds what
``make kernels`` compiled; else under ``~/.cache/platform-suspension``. Folders of other versions
are left for the user to delete (``make clean``).
"""

from __future__ import annotations

import functools
import hashlib
import os
import re
from pathlib import Path

import numba

#: Decorators that make a compiled function (numba's, and this module's :func:`jit`).
COMPILING_DECORATORS = ("jit", "njit", "overload", "overload_method", "register_jitable", "cfunc", "vectorize",
                        "guvectorize")

#: numba options of every compiled function of the package: IEEE arithmetic (no fastmath),
#: division by zero gives inf or nan (caught as a divergence), not a check at every division.
OPTIONS = dict(fastmath=False, nogil=True, error_model="numpy")


#: A decorator line, and an import from a module (its dots, its name, what it imports).
_DECORATOR = re.compile(r"^[ \t]*@([\w.]+)", re.MULTILINE)
_IMPORT = re.compile(r"^[ \t]*from[ \t]+(\.*)([\w.]*)[ \t]+import[ \t]+(\([^)]*\)|[^\n]*)", re.MULTILINE)


def _module_file(root: Path, parts) -> Path | None:
    path = root.joinpath(*parts)
    for candidate in (path / "__init__.py", path.with_suffix(".py")):
        if candidate.is_file():
            return candidate
    return None


def _imported_files(root: Path, path: Path, text: str) -> set[Path]:
    """The package's files `path` imports anywhere in it (relative or by the package's name)."""
    package = list(path.relative_to(root).parent.parts)
    found = set()
    for dots, module, names in _IMPORT.findall(text):
        module = module.split(".") if module else []
        if dots:
            parts = package[:len(package) - len(dots) + 1] + module
        elif module[:1] == [__package__]:
            parts = module[1:]
        else:
            continue
        aliases = [n.split()[0] for n in names.strip("()").replace("\\", " ").split(",") if n.split()]
        for candidate in [parts] + [parts + [alias] for alias in aliases]:
            file = _module_file(root, candidate)
            if file is not None:
                found.add(file)
    return found


def compiled_sources(root: Path | None = None) -> tuple[Path, ...]:
    """The package's files whose code compiled functions can read: those that define compiled
    functions (a decorator of :data:`COMPILING_DECORATORS`) and every package file they import,
    transitively (read as text: a file named in a comment counts too); `root` is the package's
    folder (default this package's)."""
    root = Path(__file__).parent if root is None else Path(root)
    texts, todo = {}, []
    for path in sorted(root.rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        if any(name.rsplit(".", 1)[-1] in COMPILING_DECORATORS for name in _DECORATOR.findall(text)):
            texts[path] = text
            todo.append(path)
    while todo:
        path = todo.pop()
        for file in _imported_files(root, path, texts[path]):
            if file not in texts:
                texts[file] = file.read_text(encoding="utf-8")
                todo.append(file)
    return tuple(sorted(texts))


@functools.cache
def sources_digest(root: Path | None = None) -> str:
    """SHA-256 of :func:`compiled_sources` (their paths relative to `root` and contents), hex."""
    root = Path(__file__).parent if root is None else Path(root)
    h = hashlib.sha256()
    for path in compiled_sources(root):
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


@functools.cache
def cache_folder() -> str:
    """The folder this version's compiled functions are cached in."""
    base = os.environ.get("NUMBA_CACHE_DIR") or numba.config.CACHE_DIR
    checkout = Path(__file__).resolve().parents[2] / ".numba_cache"  # a source checkout's, as make fills it
    if not base and checkout.is_dir():
        base = str(checkout)
    if not base:
        home = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        base = os.path.join(home, "platform-suspension")
    return os.path.join(base, f"platform_suspension-{sources_digest()[:16]}")


def jit(signature=None, **options):
    """``numba.njit(signature, cache=True, **OPTIONS, **options)`` in this version's cache folder.

    numba picks a function's cache folder when the function is decorated; the folder is set for
    that moment only, so functions a user compiles are cached where numba would put them.
    """

    def decorate(function):
        previous = numba.config.CACHE_DIR
        numba.config.CACHE_DIR = cache_folder()
        try:
            args = () if signature is None else (signature,)
            return numba.njit(*args, cache=True, **{**OPTIONS, **options})(function)
        finally:
            numba.config.CACHE_DIR = previous

    return decorate
