#!/usr/bin/env bash
# Executes the notebooks headless with Debian's Python (/usr/bin/python3, which has the
# packages install-deps.sh installs), through a kernel spec of our own so that no other
# Python on the PATH or in ~/.local/share/jupyter is picked up. The executed copies go to
# build/notebooks/ (the committed notebooks stay without outputs); figures to notebooks/figures/.
set -euo pipefail
cd "$(dirname "$0")/.."
work=build/notebooks
mkdir -p "$work/kernels/heavekit-python3"
cat > "$work/kernels/heavekit-python3/kernel.json" <<'JSON'
{"argv": ["/usr/bin/python3", "-m", "ipykernel_launcher", "-f", "{connection_file}"],
 "display_name": "Python 3 (Debian)", "language": "python"}
JSON
export JUPYTER_PATH="$PWD/$work" PYDEVD_DISABLE_FILE_VALIDATION=1 MPLBACKEND=Agg
for notebook in bode verification tables simulation; do
  start=$SECONDS
  /usr/bin/python3 -m nbconvert --execute --to notebook --log-level=WARN \
    --ExecutePreprocessor.kernel_name=heavekit-python3 --ExecutePreprocessor.timeout=600 \
    --output-dir "$work" "notebooks/$notebook.ipynb"
  echo "notebook $notebook: executed in $((SECONDS - start)) s"
done
