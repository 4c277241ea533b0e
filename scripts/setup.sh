#!/usr/bin/env bash
# Installs what nudge needs to build, run and train, into this checkout only, idempotently:
#   .venv/       Python virtual environment from train/requirements.txt (PyPI only):
#                MuJoCo 3.17.0 (its wheel carries the official shared library), ONNX Runtime
#                1.31.1 (same), and JAX/optax/onnx for training.
#   .deps/lib/   the native libraries the Rust build links (MuJoCo) and loads (ONNX Runtime),
#                as symlinks into .venv, beside the committed linker script libmujoco.so.
#   python/      the nudge Python package, installed into .venv (editable), with pytest.
#   EGL          Debian's libegl1 and libegl-mesa0 (apt, only if missing; root or sudo), for
#                MuJoCo's offscreen renderer (3-D videos, nudge.video).
# Nothing is downloaded from anywhere but PyPI and the Debian mirror. Safe to run again: it
# only does what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"

python="${PYTHON:-python3}"
stamp=".venv/.nudge-requirements.sha256"
want="$(sha256sum train/requirements.txt | cut -d' ' -f1)"

if [[ ! -x .venv/bin/python ]]; then
    echo "setup: creating .venv" >&2
    "$python" -m venv .venv
fi
if [[ "$(cat "$stamp" 2>/dev/null)" != "$want" ]]; then
    echo "setup: installing train/requirements.txt into .venv (PyPI)" >&2
    .venv/bin/python -m pip install --quiet --disable-pip-version-check --upgrade pip
    .venv/bin/python -m pip install --quiet --disable-pip-version-check -r train/requirements.txt
    echo "$want" > "$stamp"
fi

pkg_stamp=".venv/.nudge-python-package.sha256"
pkg_want="$(sha256sum python/pyproject.toml | cut -d' ' -f1)"
if [[ "$(cat "$pkg_stamp" 2>/dev/null)" != "$pkg_want" ]]; then
    echo "setup: installing the nudge Python package (python/, editable) into .venv" >&2
    .venv/bin/python -m pip install --quiet --disable-pip-version-check --no-deps -e ./python
    echo "$pkg_want" > "$pkg_stamp"
fi

# MuJoCo's offscreen renderer needs EGL when there is no display (Debian packages).
egl=(libegl1 libegl-mesa0)
if command -v dpkg > /dev/null && ! dpkg -s "${egl[@]}" > /dev/null 2>&1; then
    sudo=()
    [[ "$(id -u)" == 0 ]] || sudo=(sudo -n)
    echo "setup: installing ${egl[*]} (apt, for 3-D videos)" >&2
    if ! { "${sudo[@]}" apt-get install -y -qq "${egl[@]}" > /dev/null 2>&1 \
           || { "${sudo[@]}" apt-get update -qq > /dev/null 2>&1 && "${sudo[@]}" apt-get install -y -qq "${egl[@]}" > /dev/null 2>&1; }; }; then
        echo "setup: warning: could not install ${egl[*]}; 3-D videos (nudge.video) will not render" >&2
    fi
fi

site="$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
mujoco_so="$site/mujoco/libmujoco.so.3.17.0"
ort_so="$site/onnxruntime/capi/libonnxruntime.so.1.31.1"
for f in "$mujoco_so" "$ort_so"; do
    [[ -f "$f" ]] || { echo "setup: expected $f in the wheel, not found" >&2; exit 1; }
done

mkdir -p .deps/lib
ln -sfn "$mujoco_so" .deps/lib/libmujoco.so.3.17.0
ln -sfn "$ort_so" .deps/lib/libonnxruntime.so.1.31.1
ln -sfn libonnxruntime.so.1.31.1 .deps/lib/libonnxruntime.so.1
ln -sfn libonnxruntime.so.1.31.1 .deps/lib/libonnxruntime.so
ln -sfn "$site/mujoco/include" .deps/include
echo "setup: ready (MuJoCo 3.17.0 and ONNX Runtime 1.31.1 in $root/.deps/lib)" >&2
