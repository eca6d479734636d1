"""The native loop: the extension module `rtoc_campaign._native`
(`crates/campaign`, the Rust loop of `cosim::campaign` behind pyo3).

It is a binary for this platform, as the FMUs are, and travels as they do:
the client reads its bytes once (`blob`), the workers get them with the
FMUs' and load them from a file of their own (`module`), so a worker needs
this package and its requirements, not a build of the workspace. The client
finds it (`path`) at `$RTOC_CAMPAIGN_NATIVE`, else as
`target/native/_native.abi3.so` of the workspace this package sits in,
where `cargo xtask build-native` (run by `cargo xtask campaign` and
`cargo xtask test`) writes it.
"""

import hashlib
import importlib.machinery
import importlib.util
import os
import pathlib
import shutil
import sys
import tempfile

NAME = "rtoc_campaign._native"
FILE = "_native.abi3.so"
BUILD = "cargo xtask build-native"


class NativeMissing(RuntimeError):
    """The extension module is not built (or not where it is looked for)."""


def path():
    """The extension module the client uses."""
    given = os.environ.get("RTOC_CAMPAIGN_NATIVE")
    if given:
        p = pathlib.Path(given)
        if not p.is_file():
            raise NativeMissing(f"RTOC_CAMPAIGN_NATIVE={given}: no such file")
        return p
    root = pathlib.Path(__file__).resolve().parents[3]
    p = root / "target" / "native" / FILE
    if not p.is_file():
        raise NativeMissing(f"{p} not found: run `{BUILD}` (or `cargo xtask campaign ...`) first, "
                            "or use engine = \"fmpy\"")
    return p


def blob():
    """The extension module's bytes (what the workers get)."""
    return path().read_bytes()


_loaded = {}


def module(data=None):
    """The extension module: from `data` (its bytes, written to a file of
    this process once per content), or the client's own file."""
    if data is None:
        key, file = "client", path()
    else:
        key = hashlib.sha256(data).hexdigest()
        file = None
    if key in _loaded:
        return _loaded[key]
    directory = None
    if file is None:
        directory = tempfile.mkdtemp(prefix="rtoc-campaign-native-")
        file = pathlib.Path(directory) / FILE
        file.write_bytes(data)
    try:
        loader = importlib.machinery.ExtensionFileLoader(NAME, str(file))
        spec = importlib.util.spec_from_file_location(NAME, str(file), loader=loader)
        mod = importlib.util.module_from_spec(spec)
        loader.exec_module(mod)
    finally:
        if directory is not None:  # loaded (mapped): the file is no longer needed
            shutil.rmtree(directory, ignore_errors=True)
    sys.modules.setdefault(NAME, mod)
    _loaded[key] = mod
    return mod
