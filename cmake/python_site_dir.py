"""Prints where `cmake --install` puts the Python package for an installation prefix: the
site directory under the prefix that this interpreter searches (e.g. Debian's
/usr/local/lib/python3.X/dist-packages for /usr/local), else the standard
<prefix>/lib/python3.X/site-packages (a virtual environment's, a user's ~/.local).

    python3 cmake/python_site_dir.py PREFIX
"""
import os
import sys
import sysconfig

prefix = os.path.realpath(sys.argv[1])
for entry in sys.path:
    path = os.path.realpath(entry) if entry else ""
    inside = path.startswith(prefix + os.sep) and os.path.relpath(path, prefix).split(os.sep)[0] in ("lib", "lib64")
    if inside and os.path.basename(path) in ("site-packages", "dist-packages"):
        print(path)
        break
else:
    print(sysconfig.get_path("platlib", "posix_prefix", vars={"base": prefix, "platbase": prefix}))
