#!/usr/bin/env python3
"""What the .deb gives the desktop (packaging/): the MIME XML parses and update-mime-database
registers every type it defines (an XML error there silently drops all of them); the desktop file
names only MIME types that shared-mime-info or that XML define, an icon that is shipped and an Exec
that takes the file; and the installed executables do not need Embree (a bench-only peer).

usage: check_desktop_integration.py SOURCE_DIR [INSTALLED_EXECUTABLE...]
"""
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

NS = "{http://www.freedesktop.org/standards/shared-mime-info}"
SYSTEM_MIME = "/usr/share/mime/packages/freedesktop.org.xml"


def main():
    src, executables = sys.argv[1], sys.argv[2:]
    pk = os.path.join(src, "packaging")
    errors = []
    try:
        ours_root = ET.parse(os.path.join(pk, "rendervox-mime.xml")).getroot()
    except ET.ParseError as e:
        print(f"packaging/rendervox-mime.xml: {e}")
        return 1
    ours = {m.get("type") for m in ours_root.iter(NS + "mime-type")}
    known = set(ours)
    have_system = os.path.exists(SYSTEM_MIME)
    if have_system:
        for m in ET.parse(SYSTEM_MIME).getroot().iter(NS + "mime-type"):
            known.add(m.get("type"))
            known.update(a.get("type") for a in m.iter(NS + "alias"))

    desktop = {}
    with open(os.path.join(pk, "rendervox.desktop")) as f:
        for line in f:
            line = line.rstrip("\n")
            if "=" in line and not line.startswith(("#", "[")):
                key, value = line.split("=", 1)
                desktop[key] = value
    for key in ("Type", "Name", "Exec", "Icon", "MimeType", "Categories"):
        if key not in desktop:
            errors.append(f"rendervox.desktop: no {key}=")
    if not set(desktop.get("Exec", "").split()) & {"%f", "%F", "%u", "%U"}:
        errors.append("rendervox.desktop: Exec= takes no file (%f)")
    if not os.path.exists(os.path.join(pk, desktop.get("Icon", "") + ".svg")):
        errors.append(f"rendervox.desktop: icon '{desktop.get('Icon')}' is not packaging/{desktop.get('Icon')}.svg")
    for t in filter(None, desktop.get("MimeType", "").split(";")):
        if have_system and t not in known:
            errors.append(f"rendervox.desktop: MimeType {t} is neither in shared-mime-info nor in rendervox-mime.xml")

    if have_system and shutil.which("update-mime-database"):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "packages"))
            shutil.copy(SYSTEM_MIME, os.path.join(d, "packages"))
            shutil.copy(os.path.join(pk, "rendervox-mime.xml"), os.path.join(d, "packages", "rendervox.xml"))
            r = subprocess.run(["update-mime-database", d], capture_output=True, text=True)
            said = "\n".join(l for l in (r.stdout + r.stderr).splitlines() if "error" in l.lower())
            if r.returncode != 0 or said:
                errors.append(f"update-mime-database: {said or r.returncode}")
            for t in sorted(ours):
                if not os.path.exists(os.path.join(d, t + ".xml")):
                    errors.append(f"update-mime-database did not register {t}")
    if shutil.which("desktop-file-validate"):
        r = subprocess.run(["desktop-file-validate", os.path.join(pk, "rendervox.desktop")], capture_output=True, text=True)
        if r.returncode != 0:
            errors.append("desktop-file-validate: " + (r.stdout + r.stderr).strip())

    if shutil.which("objdump"):
        for exe in executables:
            r = subprocess.run(["objdump", "-p", exe], capture_output=True, text=True)
            needed = [l.split()[1] for l in r.stdout.splitlines() if l.strip().startswith("NEEDED")]
            if r.returncode != 0 or not needed:
                errors.append(f"{exe}: objdump -p found no NEEDED entries")
            for lib in needed:
                if "embree" in lib.lower():
                    errors.append(f"{exe} needs {lib}: Embree must stay a bench-only peer")

    for e in errors:
        print(e)
    print(f"{len(ours)} MIME types of our own, {len(executables)} executables checked, {len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
