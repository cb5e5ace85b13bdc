"""urplan's own PEP 517 build backend: the Python package is the extension that urplan's CMake
build makes (python/module/) plus python/urplan/, so a wheel is built by running that build
and packing its output. Offline, with Debian's tools only:

    python3 -m pip install --no-build-isolation .                 # into a venv
    python3 -m pip install --user --no-build-isolation --break-system-packages .   # user site

The build reuses the project's build folder (build/, or $URPLAN_BUILD_DIR) when it was configured
for the interpreter that runs pip; otherwise it configures one for it outside the source tree,
~/.cache/urplan/build-python-<tag>-<source key>/ ($XDG_CACHE_HOME), and shows its progress on the
terminal. The interpreter must have numpy and its C headers: Debian's /usr/bin/python3 with
python3-numpy and python3-dev is the supported one; another is refused before any build, saying so. The
version is the one of CMakeLists.txt's project(), the one urplan.__version__ reports.
"""

import base64
import hashlib
import importlib.machinery
import os
import pathlib
import re
import subprocess
import sys
import sysconfig
import zipfile

SOURCE = pathlib.Path(__file__).resolve().parents[2]
NAME = "urplan"


def _version():
    text = (SOURCE / "CMakeLists.txt").read_text()
    match = re.search(r"project\(urplan VERSION ([0-9.]+)", text)
    if not match:
        raise RuntimeError("CMakeLists.txt has no project(urplan VERSION x.y.z)")
    return match.group(1)


def _tag():
    impl = "cp%d%d" % sys.version_info[:2]
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return "%s-%s-%s" % (impl, impl, platform)


def _metadata():
    readme = (SOURCE / "README.md").read_text()
    return (
        "Metadata-Version: 2.1\n"
        "Name: %s\n"
        "Version: %s\n"
        "Summary: Certified collision-free motion planning for a UR5 (or any six-joint arm) in "
        "MuJoCo, with verified URScript export\n"
        "Requires-Python: >=3.9\n"
        "Requires-Dist: numpy\n"
        "Description-Content-Type: text/markdown\n"
        "\n%s" % (NAME, _version(), readme))


def _check_interpreter():
    """The interpreter that runs pip builds and runs the package: it needs numpy and its C
    headers. Refused, saying what to do, before anything is built (pip would otherwise build for
    minutes and then fail offline on "No matching distribution found for numpy")."""
    import importlib.util
    missing = []
    if importlib.util.find_spec("numpy") is None:
        missing.append("numpy cannot be imported")
    if not (pathlib.Path(sysconfig.get_paths()["include"]) / "Python.h").exists():
        missing.append("its C headers (Python.h) are missing")
    if missing:
        raise RuntimeError(
            "urplan's Python package is built for the interpreter that runs pip, %s (Python %d.%d), "
            "and there %s. urplan supports Debian's /usr/bin/python3 (Python 3.11 on Debian 12) with "
            "python3-numpy and python3-dev (tools/install_deps.sh installs them): "
            "/usr/bin/python3 -m venv --system-site-packages V && V/bin/pip install "
            "--no-build-isolation . ; for another interpreter, install numpy and its development "
            "headers into it first." % (sys.executable, sys.version_info[0], sys.version_info[1],
                                        " and ".join(missing)))


def _cache_build_dir():
    """A build folder outside the source tree, one per interpreter and source tree, so that the
    tree stays clean and a second install builds only what changed."""
    cache = pathlib.Path(os.environ.get("XDG_CACHE_HOME") or pathlib.Path.home() / ".cache")
    key = hashlib.sha256(str(SOURCE).encode()).hexdigest()[:12]
    return cache / "urplan" / ("build-python-%s-%s" % (_tag(), key))


def _progress(line, tty):
    """cmake's "[ 42%] ..." lines as one line on the terminal (pip shows a backend's output only
    with -v, so it goes to /dev/tty when there is one) and every line on stderr."""
    sys.stderr.write(line)
    match = re.match(r"\[\s*(\d+)%\]", line)
    if tty is not None and match:
        tty.write("\rurplan: building the Python module: %3s%%" % match.group(1))
        tty.flush()


def _build_dir():
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    candidates = []
    if os.environ.get("URPLAN_BUILD_DIR"):
        candidates.append(pathlib.Path(os.environ["URPLAN_BUILD_DIR"]))
    candidates.append(SOURCE / "build")
    for build in candidates:
        if (build / "CMakeCache.txt").exists():
            module = build / "python" / NAME / ("_urplan" + suffix)
            cache = (build / "CMakeCache.txt").read_text()
            if module.exists() or ("URPLAN_PYTHON" in cache and sys.executable in cache):
                return build, False
    return _cache_build_dir(), True


def _build():
    build, configure = _build_dir()
    if configure:
        subprocess.run(["cmake", "-S", str(SOURCE), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                        "-DURPLAN_BUILD_TESTS=OFF", "-DPython_EXECUTABLE=" + sys.executable],
                       check=True, stdout=sys.stderr)
    try:
        tty = open("/dev/tty", "w")
    except OSError:
        tty = None
    try:
        if tty is not None and configure:
            tty.write("urplan: building the Python module in %s (a few minutes the first time; "
                      "pip -v shows cmake's output)\n" % build)
        with subprocess.Popen(["cmake", "--build", str(build), "-j", str(os.cpu_count() or 2),
                               "--target", "_urplan", "urplan_python_files"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True) as p:
            for line in p.stdout:
                _progress(line, tty)
        if p.returncode != 0:
            raise subprocess.CalledProcessError(p.returncode, p.args)
        if tty is not None:
            tty.write("\n")
    finally:
        if tty is not None:
            tty.close()
    package = build / "python" / NAME
    module = package / ("_urplan" + importlib.machinery.EXTENSION_SUFFIXES[0])
    if not module.exists():
        raise RuntimeError("%s was not built for %s (its build folder %s was configured for "
                           "another Python; set URPLAN_BUILD_DIR)" % (module.name, sys.executable,
                                                                      build))
    return package, module


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return "%s,sha256=%s,%d" % (name, digest, len(data))


def _dist_info():
    return "%s-%s.dist-info" % (NAME, _version())


def _write_metadata(directory):
    info = pathlib.Path(directory) / _dist_info()
    info.mkdir(parents=True, exist_ok=True)
    (info / "METADATA").write_text(_metadata())
    return info.name


def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    _check_interpreter()
    return _write_metadata(metadata_directory)


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    _check_interpreter()
    package, module = _build()
    files = {
        NAME + "/__init__.py": (package / "__init__.py").read_bytes(),
        NAME + "/" + module.name: module.read_bytes(),
    }
    for extra in ("__init__.pyi", "py.typed", "data.py", "distributed.py"):
        path = SOURCE / "python" / NAME / extra
        if path.exists():
            files[NAME + "/" + extra] = path.read_bytes()
    # The example models (urplan.data): the repository's mjcf/, paths kept.
    for path in sorted((SOURCE / "mjcf").rglob("*")):
        if path.is_file():
            files[NAME + "/mjcf/" + path.relative_to(SOURCE / "mjcf").as_posix()] = path.read_bytes()
    info = _dist_info()
    files[info + "/METADATA"] = _metadata().encode()
    files[info + "/WHEEL"] = ("Wheel-Version: 1.0\nGenerator: urplan_build\nRoot-Is-Purelib: false\n"
                              "Tag: %s\n" % _tag()).encode()
    files[info + "/top_level.txt"] = (NAME + "\n").encode()
    record = [_record_line(name, data) for name, data in files.items()]
    record.append(info + "/RECORD,,")
    files[info + "/RECORD"] = ("\n".join(record) + "\n").encode()
    wheel = "%s-%s-%s.whl" % (NAME, _version(), _tag())
    path = pathlib.Path(wheel_directory) / wheel
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in files.items():
            z.writestr(name, data)
    return wheel
