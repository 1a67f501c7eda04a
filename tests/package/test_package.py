"""The Debian package: built by CPack from a build tree, then installed into a clean place and
used from there (registered in CMakeLists.txt as package.deb; run by /usr/bin/python3):

1. the .deb's control fields (Depends: freecad-python3 and the packages of this system's OCCT
   and TBB runtime libraries the module links, as dpkg-shlibdeps finds them: libocct-*-7.6 on
   Debian 12, libocct-*-7.8 on Debian 13) and its files (the Mod folder in /usr/share/freecad/Mod/Tracer, the
   module, no byte code);
2. extracted with dpkg -x into a temporary root, linked as the only Tracer of a fresh HOME:
   `import Tracer` comes from there, the demo runs, and (unless step 3 runs it) a document
   test passes;
3. as root (CI) with no freecad-tracer installed before: dpkg -i, the same three checks with a
   fresh HOME that has no Mod folder at all (FreeCAD finds the system copy), then dpkg -r, after
   which none of the package's files nor /usr/share/freecad/Mod/Tracer is left. Anything that
   was installed before is left alone (the step is skipped, and says so).

    /usr/bin/python3 tests/package/test_package.py --build build --source . --out /tmp/pkg
Exit 0 on success, 1 on failure, 77 (skipped) without dpkg-deb or cpack.
"""

import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import time

SKIP = 77
PACKAGE = "freecad-tracer"
SYSTEM_MOD = "/usr/share/freecad/Mod/Tracer"
SHARED_DIRS = {"usr", "usr/share", "usr/share/freecad", "usr/share/freecad/Mod"}  # FreeCAD's own
REQUIRED = ["Init.py", "InitGui.py", "package.xml", "Tracer/__init__.py", "Tracer/features/track.py",
            "Tracer/gui/preferences_page.py", "Resources/ui/preferences.ui", "Resources/icons/Tracer.svg"]
NEEDED_DEPENDS = ["freecad-python3", "python3-numpy"]  # by name; the libraries' packages are this system's
OCCT_PACKAGES = ["libocct-foundation", "libocct-modeling-data", "libocct-modeling-algorithms"]  # + "-7.6", "-7.8"

failures = []


def check(name, ok, detail=""):
    print(f"{'PASS' if ok else 'FAIL'}: {name}{'' if ok or not detail else ' -- ' + str(detail)}", flush=True)
    if not ok:
        failures.append(name)
    return ok


def run(cmd, env=None, check_status=True):
    print("$ " + " ".join(cmd), flush=True)
    done = subprocess.run(cmd, env=env, text=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if check_status and done.returncode != 0:
        print(done.stdout[-4000:])
        raise RuntimeError(f"{cmd[0]} failed with status {done.returncode}")
    return done


def dpkg(args):
    """dpkg with a few retries while another dpkg or apt holds the lock."""
    for attempt in range(30):
        done = run(["dpkg"] + args, check_status=False)
        if done.returncode == 0:
            return done
        if "lock" not in done.stdout:
            print(done.stdout[-4000:])
            raise RuntimeError(f"dpkg {' '.join(args)} failed")
        time.sleep(2)
    raise RuntimeError(f"dpkg {' '.join(args)}: the dpkg lock stayed taken")


def build_deb(build, out):
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    run(["cpack", "-G", "DEB", "--config", os.path.join(build, "CPackConfig.cmake"), "-B", out])
    debs = glob.glob(os.path.join(out, "*.deb"))
    if len(debs) != 1:
        raise RuntimeError(f"cpack made {len(debs)} packages in {out}")
    return debs[0]


def package_entries(deb):
    """(files, directories) of the package, as paths relative to / without './'."""
    files, dirs = [], []
    for line in run(["dpkg-deb", "-c", deb]).stdout.splitlines():
        mode, path = line.split()[0], line.split()[-1]
        path = path[2:].rstrip("/") if path.startswith("./") else path.rstrip("/")
        if path:
            (dirs if mode.startswith("d") else files).append(path)
    return files, dirs


def linked_packages(build):
    """The packages of this system that hold the OCCT and TBB libraries the built module links
    (ldd, then dpkg -S): libocct-*-7.6 and libtbb12 on Debian 12, libocct-*-7.8 on Debian 13."""
    modules = glob.glob(os.path.join(build, "Mod", "Tracer", "Tracer", "_core*.so"))
    if len(modules) != 1:
        raise RuntimeError(f"not one staged module in {build}: {modules}")
    needed = {line.split("[", 1)[1].rstrip("]") for line in run(["readelf", "-d", modules[0]]).stdout.splitlines()
              if "(NEEDED)" in line}  # what it links itself (ldd also lists what those link)
    owners = set()
    for line in run(["ldd", modules[0]]).stdout.splitlines():
        name, _, where = line.strip().partition(" => ")
        if name in needed and name.startswith(("libTK", "libtbb")) and where.startswith("/"):
            path = os.path.realpath(where.split(" (")[0])
            owners.add(run(["dpkg", "-S", path]).stdout.split(":")[0])
    return owners


def check_package(deb, build):
    fields = run(["dpkg-deb", "-f", deb, "Package", "Depends"]).stdout
    check("package name", f"Package: {PACKAGE}" in fields, fields)
    depends = fields.split("Depends:", 1)[-1]
    names = {d.strip().split()[0] for d in depends.replace("|", ",").split(",") if d.strip()}
    linked = linked_packages(build)
    print("the module links the libraries of", " ".join(sorted(linked)))
    occt = [p for p in linked if p.rsplit("-", 1)[0] in OCCT_PACKAGES]
    check("the module links this system's OCCT (foundation, modeling data and algorithms) and TBB",
          len(occt) == len(OCCT_PACKAGES) and any(p.startswith("libtbb") for p in linked), sorted(linked))
    check("Depends: FreeCAD, NumPy and this system's packages of the OCCT and TBB libraries the module links",
          all(n in names for n in NEEDED_DEPENDS + sorted(linked)), sorted(names))
    files, dirs = package_entries(deb)
    mod = SYSTEM_MOD.lstrip("/")
    check("every file in FreeCAD's system Mod folder", all(f.startswith(mod + "/") for f in files),
          [f for f in files if not f.startswith(mod + "/")])
    check("the Mod folder's files", all(f"{mod}/{r}" in files for r in REQUIRED),
          [r for r in REQUIRED if f"{mod}/{r}" not in files])
    check("the C++ module", any(f.startswith(f"{mod}/Tracer/_core") and f.endswith(".so") for f in files))
    check("no byte code in the package", not any("__pycache__" in f or f.endswith(".pyc") for f in files))
    return files, dirs


CHECK_SCRIPT = r'''
import os
import sys

import Tracer
from Tracer import demo

expected = os.path.realpath(os.environ["TRACER_EXPECT_DIR"])
found = os.path.realpath(Tracer.__file__)
print("Tracer imported from", found)
if not found.startswith(expected + os.sep):
    raise SystemExit(f"Tracer comes from {found}, not from {expected}")
import Tracer._core  # noqa: F401  (the C++ module of the installed copy)
if not os.path.realpath(Tracer._core.__file__).startswith(expected + os.sep):
    raise SystemExit(f"Tracer._core comes from {Tracer._core.__file__}")
import FreeCAD
meta = FreeCAD.Metadata(os.path.join(expected, "package.xml"))
workbenches = meta.Content.get("workbench", [])
if not (meta.supportsCurrentFreeCAD() and workbenches and all(w.supportsCurrentFreeCAD() for w in workbenches)):
    raise SystemExit(f"package.xml (FreeCAD {meta.FreeCADMin} to {meta.FreeCADMax}) excludes FreeCAD {FreeCAD.Version()[:3]}")
print("package.xml: FreeCAD", meta.FreeCADMin, "to", meta.FreeCADMax, "takes this FreeCAD,", ".".join(FreeCAD.Version()[:3]))
path, res = demo.run(os.environ["TRACER_DEMO_OUT"], frames=11, log=lambda s: None)
wrong = [f.time for f in res.frames if demo.exact_loop_count(f.time) not in (None, len(f.loops))]
if wrong or not os.path.isfile(path):
    raise SystemExit(f"demo: wrong loop counts at {wrong}, document {path}")
print("demo ran:", path)
'''


def freecad_checks(label, home, expect_dir, source, out, document_test=True):
    """`import Tracer` from expect_dir, the demo, and (document_test) a document test, in freecadcmd."""
    os.makedirs(out, exist_ok=True)
    script = os.path.join(out, "check_installed.py")
    with open(script, "w") as f:
        f.write(CHECK_SCRIPT)
    env = dict(os.environ, HOME=home, MPLBACKEND="Agg", TRACER_EXPECT_DIR=expect_dir,
               TRACER_DEMO_OUT=os.path.join(out, "demo"), TRACER_RUN=script)
    fcrun = os.path.join(source, "scripts", "fcrun.py")
    done = run(["freecadcmd", fcrun], env=env, check_status=False)
    ok = check(f"{label}: import Tracer from the installed copy, and the demo", done.returncode == 0, done.stdout[-3000:])
    if ok:
        print("\n".join(l for l in done.stdout.splitlines() if l.startswith(("Tracer imported", "package.xml:", "demo ran"))))
    if not document_test:
        return
    env.update(TRACER_RUN=os.path.join(source, "tests", "freecad", "run_unittest.py"),
               TRACER_TEST_MODULE=os.path.join(source, "tests", "freecad", "test_track_document.py"),
               TRACER_TEST_OUT=os.path.join(out, "test"))
    done = run(["freecadcmd", fcrun], env=env, check_status=False)
    summary = [l for l in done.stdout.splitlines() if " passed, " in l]
    check(f"{label}: the document test test_track_document against the installed copy", done.returncode == 0,
          done.stdout[-3000:])
    print(summary[-1] if summary else "(no summary)")


def installed_status():
    done = subprocess.run(["dpkg-query", "-W", "-f=${Status}", PACKAGE], text=True, capture_output=True)
    return done.stdout.strip() if done.returncode == 0 else ""


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    for tool in ("dpkg-deb", "cpack", "freecadcmd"):
        if shutil.which(tool) is None:
            print(f"SKIP: no {tool}")
            return SKIP
    out = os.path.abspath(args.out)
    deb = build_deb(os.path.abspath(args.build), os.path.join(out, "deb"))
    print("package:", deb, os.path.getsize(deb), "bytes")
    files, dirs = check_package(deb, os.path.abspath(args.build))

    # 2. Extracted into a temporary root, the only Tracer of a fresh HOME.
    scratch = tempfile.mkdtemp(prefix="tracer_package_")
    try:
        root = os.path.join(scratch, "root")
        run(["dpkg", "-x", deb, root])
        home = os.path.join(scratch, "home")
        mods = os.path.join(home, ".local", "share", "FreeCAD", "Mod")
        os.makedirs(mods)
        os.symlink(root + SYSTEM_MOD, os.path.join(mods, "Tracer"))
        # 3. below runs the document test from the system Mod folder; without it, it runs here.
        before = installed_status()
        real = (os.geteuid() == 0 and not before and not os.path.exists(SYSTEM_MOD)
                and os.environ.get("TRACER_PACKAGE_INSTALL", "1") != "0")
        freecad_checks("dpkg -x", home, root + SYSTEM_MOD, os.path.abspath(args.source), os.path.join(out, "extracted"),
                       document_test=not real)

        # 3. A real install, as root only, when nothing of ours is installed already.
        if os.geteuid() != 0:
            print("SKIP (step 3): not root, so no dpkg -i (the CI runs as root)")
        elif os.environ.get("TRACER_PACKAGE_INSTALL", "1") == "0":
            print("SKIP (step 3): TRACER_PACKAGE_INSTALL=0, so no dpkg -i")
        elif not real:
            print(f"SKIP (step 3): {PACKAGE} is installed already ({before or SYSTEM_MOD + ' exists'}); left alone")
        else:
            try:
                dpkg(["-i", deb])
                check("dpkg -i installs it", installed_status() == "install ok installed", installed_status())
                bare = os.path.join(scratch, "bare-home")  # no Mod folder: FreeCAD's system one only
                os.makedirs(bare)
                freecad_checks("dpkg -i", bare, SYSTEM_MOD, os.path.abspath(args.source), os.path.join(out, "installed"))
            finally:
                dpkg(["-r", PACKAGE])
            left = [p for p in files + [d for d in dirs if d not in SHARED_DIRS] if os.path.lexists("/" + p)]
            check("dpkg -r leaves none of the package's files", not left, left[:20])
            check("dpkg -r leaves no Tracer folder (byte code included)", not os.path.exists(SYSTEM_MOD))
            check("dpkg -r: not installed any more", installed_status() in ("", "unknown ok not-installed",
                                                                           "deinstall ok not-installed"),
                  installed_status())
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    print(f"{'FAILED: ' + ', '.join(failures) if failures else 'all passed'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
