#!/usr/bin/env bash
# ctest's python.pip_install: `pip install .` of the checkout into a fresh virtual environment
# (the distribution's packages visible, nothing downloaded), then the pytest suite against the
# installed module. Arguments: PYTHON SOURCE_DIR WORK_DIR EXTENSION; the built extension is
# reused (AMCD_EXTENSION, setup.py) so no second CMake build runs.
set -euo pipefail
python="$1" source="$2" extension="$4"
work="$(mkdir -p "$3" && cd "$3" && pwd)"
venv="$work/venv"
rm -rf "$venv"
"$python" -m venv --system-site-packages "$venv"
AMCD_EXTENSION="$extension" "$venv/bin/python" -m pip install -q --no-build-isolation --no-index "$source"
cd "$work"  # not the source tree: `import amcd` finds the installed package
installed="$(env -u PYTHONPATH "$venv/bin/python" -c 'import amcd, os; print(os.path.dirname(amcd.__file__))')"
case "$installed" in
  "$venv"/*) ;;
  *) echo "pip_install_test: amcd imported from $installed, not the virtual environment" >&2; exit 1 ;;
esac
for file in __init__.pyi py.typed plot.py; do
  [ -f "$installed/$file" ] || { echo "pip_install_test: $file not installed" >&2; exit 1; }
done
env -u PYTHONPATH "$venv/bin/python" -m pytest -q -p no:cacheprovider "$source/python/tests"
