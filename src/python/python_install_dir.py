"""Prints the directory where the running python3 finds packages installed under a prefix
(argv[1]), relative to the prefix (so that `cmake --install --prefix P` moves it along);
used by CMakeLists.txt for `cmake --install`.

Debian's python3 reads /usr/local/lib/python3.X/dist-packages (scheme posix_local) and
/usr/lib/python3/dist-packages (deb_system); any other prefix gets the standard layout
<prefix>/lib/python3.X/site-packages (add it to PYTHONPATH)."""
import os
import sys
import sysconfig

prefix = sys.argv[1].rstrip("/") or "/"
schemes = sysconfig.get_scheme_names()
if prefix == "/usr/local" and "posix_local" in schemes:
    path = sysconfig.get_path("platlib", "posix_local")
elif prefix == "/usr" and "deb_system" in schemes:
    path = sysconfig.get_path("platlib", "deb_system")
else:
    path = sysconfig.get_path("platlib", "posix_prefix", vars={"platbase": prefix, "base": prefix})
print(os.path.relpath(path, prefix) if path.startswith(prefix.rstrip("/") + "/") else path)
