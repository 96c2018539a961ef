#!/usr/bin/env bash
# `cmake --install` of the Python module into a scratch prefix, then an import from there in a clean
# folder; and, for the configured prefix, that the interpreter looks in the install folder by itself.
#   check_install.sh PYTHON BUILD_DIR CONFIGURED_PREFIX REL_DIR WORK_DIR
set -euo pipefail
python=$1 build=$2 configured=$3 rel=$4 work=$5
rm -rf "$work" && mkdir -p "$work/cwd"
cmake --install "$build" --prefix "$work/prefix" --component python > "$work/install.log"
test -n "$(ls "$work/prefix/$rel"/mcmotion*.so)" || { echo "no module in $work/prefix/$rel"; exit 1; }
cd "$work/cwd"
PYTHONPATH="$work/prefix/$rel" "$python" -c "
import mcmotion, sys
assert mcmotion.__file__.startswith('$work/prefix/'), mcmotion.__file__
m = mcmotion.sample_models.pendulum()
print('installed module', mcmotion.__file__, 'version', mcmotion.__version__, 'nv', m.nv)"
# Where a plain `cmake --install build` puts it: on the interpreter's own path when the prefix is its
# site folder's (Debian: /usr/local -> /usr/local/lib/python3.X/dist-packages).
"$python" -c "
import os, site, sysconfig
target = os.path.normpath(os.path.join('$configured', '$rel'))
platlib = os.path.normpath(sysconfig.get_path('platlib'))
if target == platlib:  # site adds these folders to sys.path once they exist
    assert target in [os.path.normpath(p) for p in site.getsitepackages()], (target, site.getsitepackages())
    print('default install folder', target, 'is one of the interpreter\'s site folders')
else:
    print('install folder', target, 'is not this interpreter\'s site folder: set PYTHONPATH to it')"
