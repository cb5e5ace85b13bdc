"""urplan's own PEP 517 build backend: the Python package is the extension that urplan's CMake
build makes (python/module/) plus python/urplan/, so a wheel is built by running that build
and packing its output. Offline, with Debian's tools only:

    python3 -m pip install --no-build-isolation .                 # into a venv
    python3 -m pip install --user --no-build-isolation --break-system-packages .   # user site

The build reuses the project's build folder (build/, or $URPLAN_BUILD_DIR) when it was configured
for the interpreter that runs pip; otherwise it configures build-python-<tag>/ for it. The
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
    return SOURCE / ("build-python-" + _tag()), True


def _build():
    build, configure = _build_dir()
    if configure:
        subprocess.run(["cmake", "-S", str(SOURCE), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                        "-DURPLAN_BUILD_TESTS=OFF", "-DPython_EXECUTABLE=" + sys.executable],
                       check=True, stdout=sys.stderr)
    subprocess.run(["cmake", "--build", str(build), "-j", str(os.cpu_count() or 2), "--target",
                    "_urplan", "urplan_python_files"], check=True, stdout=sys.stderr)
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
    return _write_metadata(metadata_directory)


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    package, module = _build()
    files = {
        NAME + "/__init__.py": (package / "__init__.py").read_bytes(),
        NAME + "/" + module.name: module.read_bytes(),
    }
    for extra in ("__init__.pyi", "py.typed", "data.py"):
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
