"""write_atomically on a real filesystem that fills: the old file stays whole, nothing is left over."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from marine_common.atomic_file import write_atomically

SRC = Path(__file__).resolve().parents[1]


def test_a_file_is_replaced_whole(tmp_path):
    target = tmp_path / "metrics.json"
    target.write_text("old")
    write_atomically(target, "new " * 1000)
    assert target.read_text() == "new " * 1000
    assert [p.name for p in tmp_path.iterdir()] == ["metrics.json"]


@pytest.mark.skipif(shutil.which("unshare") is None, reason="needs unshare (a private mount namespace)")
def test_on_a_full_disk_the_old_file_stays_and_no_temporary_is_left(tmp_path):
    # A 16 KiB tmpfs in a mount namespace of its own: the kernel's ENOSPC, not a stand-in.
    mount = tmp_path / "small"
    mount.mkdir()
    script = (
        "import sys, os; sys.path.insert(0, sys.argv[1])\n"
        "from marine_common.atomic_file import write_atomically\n"
        "d = sys.argv[2]; write_atomically(d + '/metrics.json', 'old')\n"
        "try:\n"
        "    write_atomically(d + '/metrics.json', 'x' * 100000)\n"
        "    print('no error')\n"
        "except OSError as exc:\n"
        "    print('errno', exc.errno, open(d + '/metrics.json').read(), sorted(os.listdir(d)))\n"
    )
    shell = f'mount -t tmpfs -o size=16k tmpfs "{mount}" && "$0" -c "$1" "$2" "$3"'
    out = subprocess.run(
        ["unshare", "-m", "sh", "-c", shell, sys.executable, script, str(SRC), str(mount)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    if out.returncode != 0 and "mount" in out.stderr:
        pytest.skip(f"cannot mount a tmpfs here: {out.stderr.strip()}")
    assert out.stdout.strip() == "errno 28 old ['metrics.json']", out.stdout + out.stderr
