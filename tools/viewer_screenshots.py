"""Screenshots of a walk in the rerun viewer, as `hsrwalk view` shows it: run by `nox -s viewer`.

Simulates one walk (``hsrwalk simulate``), writes the stored layout of
:func:`hsrwalk.record.rerun.viewer_blueprint` beside it, opens both in the native rerun viewer
and, for each time, saves the whole window and the side and oblique 3D views as PNG files. The
viewer's log is kept in ``viewer-log.txt``; the script fails if the viewer logged an error.

It needs a display and Vulkan: `nox -s viewer` runs it under a virtual X server (``xvfb-run``)
with Mesa's software Vulkan (lavapipe), e.g. after
``apt-get install -y xvfb xauth mesa-vulkan-drivers``. Nothing is downloaded.

    xvfb-run -a -s "-screen 0 1600x2000x24" python tools/viewer_screenshots.py --out runs/viewer
"""

from __future__ import annotations

import argparse
import os
import socket
import subprocess
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

if TYPE_CHECKING:
    from rerun.experimental import ViewerClient

ROOT = Path(__file__).resolve().parents[1]
# Messages of the viewer about this machine, not about the recording
ENVIRONMENT = ("Docker", "Software rasterizer", "XSETTINGS", "XRandR", "locale", "clipboard")


def simulate(out: Path, spec: Path, condition: str) -> Path:
    """One walk into ``out`` (trace.parquet, run.rrd); returns its run directory."""
    cmd = [sys.executable, "-m", "hsrwalk", "simulate", str(spec), "--condition", condition]
    subprocess.run([*cmd, "--out", str(out)], check=True, stdout=subprocess.DEVNULL)
    return out


def free_port() -> int:
    """A TCP port free on this machine now (the viewer's gRPC server listens on it)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def start_viewer(
    files: list[Path], size: str, log: Path
) -> tuple[subprocess.Popen[bytes], ViewerClient]:
    """The native viewer on ``files``, and a client connected to it once it answers."""
    from rerun.experimental import ViewerClient

    from hsrwalk.record.rerun import rerun_cli

    port = free_port()
    cmd = [rerun_cli(), "--port", str(port), "--window-size", size, "--hide-welcome-screen"]
    env = {**os.environ, "RERUN_ANALYTICS": "0"}
    with log.open("w") as sink:
        proc = subprocess.Popen(
            [*cmd, *map(str, files)], stdout=sink, stderr=subprocess.STDOUT, env=env
        )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise SystemExit(f"the viewer exited ({proc.returncode}); see {log}")
        try:
            client = ViewerClient.connect(f"rerun+http://127.0.0.1:{port}/proxy")
            state = client.get_state()
            if state.active_recording and any(v.name == "side" for v in state.views):
                time.sleep(10.0)  # the viewer's notices about this machine fade out
                return proc, client
        except Exception:  # not listening yet
            pass
        time.sleep(1.0)
    proc.terminate()
    raise SystemExit(f"the viewer did not show the recording within 120 s; see {log}")


def shoot(client: ViewerClient, out: Path, times: list[float]) -> list[Path]:
    """Whole window and each 3D view at each time [s]; returns the files written."""
    views = {v.name: v.view_id for v in client.get_state().views if v.view_class == "3D"}
    written = []
    for t in times:
        client.set_time("time", duration=t, play_state="paused")
        time.sleep(1.0)
        stem = f"t{t:04.1f}s"
        shots = {f"viewer-{stem}.png": None} | {
            f"{name}-{stem}.png": vid for name, vid in views.items()
        }
        for fname, vid in shots.items():
            client.save_screenshot(str(out / fname), view_id=vid)
            written.append(out / fname)
    return written


def errors(client: ViewerClient) -> list[str]:
    """The viewer's warnings and errors about the data (not about this machine)."""
    return [
        f"{e.level} {e.target}: {e.message}"
        for e in client.get_logs()
        if e.level in ("WARN", "ERROR") and not any(k in e.message for k in ENVIRONMENT)
    ]


def readme_image(src: Path, dst: Path, limit: int = 300_000) -> None:
    """``src`` re-encoded as a small PNG at ``dst``: as it is, or in 256 colours if over ``limit`` [bytes]."""
    from PIL import Image

    im = Image.open(src).convert("RGB")
    im.save(dst, optimize=True)
    if dst.stat().st_size > limit:
        im.quantize(colors=256, method=Image.Quantize.FASTOCTREE).save(dst, optimize=True)


def main() -> None:
    """Parse the arguments, make the walk and its screenshots."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "runs" / "viewer")
    ap.add_argument("--spec", type=Path, default=ROOT / "experiments" / "walk.yaml")
    ap.add_argument("--condition", default="cpg-feedback")
    ap.add_argument("--times", type=float, nargs="+", default=[1.4, 2.6, 3.2, 3.8])
    ap.add_argument("--size", default="1600x700", help="viewer window [logical points]")
    ap.add_argument("--readme", type=Path, help="also write the first time's window here")
    args = ap.parse_args()
    from hsrwalk.record.rerun import viewer_blueprint

    out = args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    run = simulate(out / "walk", args.spec, args.condition)
    trace = pd.read_parquet(run / "trace.parquet", columns=["base_x", "base_y"])
    look_at = (float(trace["base_x"].mean()), float(trace["base_y"].mean()), 0.2)
    viewer_blueprint(look_at).save("hsrwalk", out / "viewer.rbl")
    proc, client = start_viewer(
        [run / "run.rrd", out / "viewer.rbl"], args.size, out / "viewer-log.txt"
    )
    try:
        written = shoot(client, out, args.times)
        problems = errors(client)
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    if args.readme:
        readme_image(written[0], args.readme)
        written.append(args.readme)
    print("\n".join(map(str, written)))
    print(f"{len(problems)} viewer warning(s) or error(s) about the data", *problems, sep="\n")
    if any(p.startswith("ERROR") for p in problems):
        raise SystemExit(1)


if __name__ == "__main__":
    main()
