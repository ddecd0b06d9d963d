#!/usr/bin/env python3
"""The real sinew-gui through the tutorial, on a real X server, driven by the keyboard.

Starts Xvfb and the openbox window manager, opens a copy of the ten-muscle model in
sinew-gui and, with keys only (xdotool): Ctrl+D, types 20 Enter into the three joint angles,
F6, Ctrl+S. The saved file's motor neuron activations must equal what `sinew equilibrate`
saves for the same posture. Then, as a user would: Ctrl+Z / Ctrl+Shift+Z with the focus
still in a spin box (undo and redo the equilibration), Ctrl+F and Ctrl+E from the search box
(the screenshot dialog opens), twenty runs (F5, Ctrl+R) whose resident memory must stay that
of two, and Ctrl+Q.

Usage: EndToEnd.py --gui sinew-gui --cli sinew --model FILE --xvfb Xvfb --wm openbox
                   --xdotool xdotool --xprop xprop --work DIR
Exit status 0 when every check passes; the failing check is printed otherwise.
"""
import argparse
import os
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

JOINTS = ["link1rz", "link2rz", "link3rz"]


class Failure(Exception):
    pass


def wait_for(what, predicate, timeout=60.0, step=0.1):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(step)
    raise Failure(f"timed out after {timeout:.0f} s waiting for {what}")


class Desktop:
    """An X server with a window manager, and the commands that talk to it."""

    def __init__(self, args, work):
        self.args = args
        self.processes = []
        read, write = os.pipe()
        # -displayfd: the server picks a free display and writes its number.
        xvfb = subprocess.Popen([args.xvfb, "-displayfd", str(write), "-screen", "0", "1600x1000x24",
                                 "-nolisten", "tcp"], pass_fds=[write],
                                stdout=subprocess.DEVNULL, stderr=open(os.path.join(work, "xvfb.log"), "w"))
        os.close(write)
        self.processes.append(xvfb)
        number = b""
        while not number.endswith(b"\n"):
            chunk = os.read(read, 16)
            if not chunk:
                raise Failure("Xvfb did not start (see xvfb.log)")
            number += chunk
        os.close(read)
        self.env = dict(os.environ, DISPLAY=":" + number.decode().strip())
        self.env.pop("QT_QPA_PLATFORM", None)  # the real xcb platform, not offscreen
        wm = subprocess.Popen([args.wm], env=self.env, stdout=subprocess.DEVNULL,
                              stderr=open(os.path.join(work, "openbox.log"), "w"))
        self.processes.append(wm)
        wait_for("the window manager", lambda: b"window id" in self.run(
            [args.xprop, "-root", "_NET_SUPPORTING_WM_CHECK"], check=False))

    def run(self, command, check=True):
        r = subprocess.run(command, env=self.env, capture_output=True, timeout=60)
        if check and r.returncode != 0:
            raise Failure(f"{' '.join(command)} failed: {r.stderr.decode(errors='replace')}")
        return r.stdout

    def xdotool(self, *words, check=True):
        return self.run([self.args.xdotool, *words], check=check).decode().strip()

    def key(self, *keys):
        self.xdotool("key", "--clearmodifiers", "--delay", "60", *keys)
        time.sleep(0.3)  # let the application process them

    def type(self, text):
        self.xdotool("type", "--clearmodifiers", "--delay", "60", text)
        time.sleep(0.2)

    def windows(self, name):
        out = self.xdotool("search", "--onlyvisible", "--name", name, check=False)
        return [w for w in out.split() if w]

    def title(self, window):
        return self.xdotool("getwindowname", window, check=False)

    def close(self):
        for p in reversed(self.processes):
            if p.poll() is None:
                p.terminate()
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    p.kill()


def synapses(path):
    """Motor neuron name -> the first number of its constant <Synapse>."""
    out = {}
    for neuron in ET.parse(path).getroot().iter("Neuron"):
        for s in neuron.iter("Synapse"):
            if (s.get("Type") or "").lower() == "constant":
                out[neuron.get("Name")] = float(s.text.split()[0])
    return out


def resident_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise Failure("no VmRSS")


def check(condition, message):
    if not condition:
        raise Failure(message)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for name in ["gui", "cli", "model", "xvfb", "wm", "xdotool", "xprop", "work"]:
        p.add_argument("--" + name, required=True)
    args = p.parse_args()
    work = args.work
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "config"))
    model = os.path.join(work, "three_link_pendulum_muscles.nmcb")
    shutil.copyfile(args.model, model)
    name = os.path.basename(model)

    # What the command line saves for the tutorial's posture.
    expected_file = os.path.join(work, "cli.nmcb")
    sets = sum([["--set", f"{j}=20deg"] for j in JOINTS], [])
    r = subprocess.run([args.cli, "equilibrate", model, *sets, "-o", expected_file], capture_output=True)
    check(r.returncode == 0, f"sinew equilibrate failed: {r.stderr.decode()}")
    expected = synapses(expected_file)
    check(len(expected) == 10, f"expected ten motor neurons, got {expected}")

    desktop = Desktop(args, work)
    gui = None
    try:
        env = dict(desktop.env, XDG_CONFIG_HOME=os.path.join(work, "config"),
                   SINEW_PREFERENCES=os.path.join(work, "preferences.json"))
        gui_log = os.path.join(work, "sinew-gui.log")
        gui = subprocess.Popen([args.gui, "--window-size", "1400x900", model], env=env,
                               stdout=open(gui_log, "w"), stderr=subprocess.STDOUT)
        window = wait_for("the main window", lambda: desktop.windows(name + r".* — Sinew"))[0]
        desktop.xdotool("windowactivate", "--sync", window)
        wait_for("the window to have the focus", lambda: desktop.xdotool("getactivewindow", check=False) == window)
        time.sleep(1.0)  # the first frame

        # The tutorial's posture with the keyboard: Ctrl+D puts the focus in the first joint.
        desktop.key("ctrl+d")
        for i, joint in enumerate(JOINTS):
            if i:
                desktop.key("Tab", "Tab", "Tab")  # its Locked box, the next slider, its spin box
            desktop.key("ctrl+a")
            desktop.type("20")
            desktop.key("Return")
        wait_for("the edits to mark the file modified", lambda: "*" in desktop.title(window), 10)

        desktop.key("F6")
        desktop.key("ctrl+s")
        wait_for("the save", lambda: "*" not in desktop.title(window), 30)
        saved = synapses(model)
        for neuron, value in expected.items():
            check(neuron in saved, f"{neuron} is not in the saved file")
            check(abs(saved[neuron] - value) <= 1e-12 * max(1.0, abs(value)),
                  f"{neuron}: the GUI saved {saved[neuron]!r}, sinew equilibrate {value!r}")
        tree = ET.parse(model).getroot()
        for dof in tree.iter("DegreeOfFreedom"):
            if dof.get("Name") in JOINTS:
                q = float(dof.find("State").text.split()[0])
                check(abs(q - 0.3490658503988659) < 1e-12, f"{dof.get('Name')} saved at {q} rad, not 20 deg")
        print("tutorial: the saved activations equal sinew equilibrate's", flush=True)

        # Undo and redo with the focus still in the last spin box (committed with Enter).
        desktop.key("ctrl+z")
        wait_for("Ctrl+Z in a spin box to undo the equilibration", lambda: "*" in desktop.title(window), 10)
        desktop.key("ctrl+shift+z")
        wait_for("Ctrl+Shift+Z to redo it", lambda: "*" not in desktop.title(window), 10)

        # Ctrl+F focuses the search box; Ctrl+E there opens Export Screenshot (a line edit
        # would take it as end-of-line); Escape closes the dialog.
        desktop.key("ctrl+f")
        desktop.type("Mass")
        desktop.key("ctrl+e")
        dialog = wait_for("the Export Screenshot dialog", lambda: desktop.windows("Export Screenshot"), 10)[0]
        desktop.key("Escape")
        wait_for("the dialog to close", lambda: not desktop.windows("Export Screenshot"), 10)
        del dialog
        desktop.xdotool("windowactivate", "--sync", window)
        print("shortcuts: undo/redo in a spin box and Ctrl+E in the search box reach the window", flush=True)

        # Twenty runs of the one-second fall and resets: memory after twenty is that of two.
        rss = []
        for run in range(20):
            desktop.key("F5")
            time.sleep(1.4)  # a real-time run of one simulated second
            desktop.key("ctrl+r")
            time.sleep(0.4)
            if run in (1, 19):
                rss.append(resident_kb(gui.pid))
        growth = rss[1] - rss[0]
        print(f"memory: {rss[0]} kB resident after 2 runs, {rss[1]} kB after 20", flush=True)
        check(growth < 40 * 1024, f"resident memory grew by {growth} kB over 18 runs")

        desktop.key("ctrl+q")
        code = gui.wait(30)
        check(code == 0, f"sinew-gui exited with {code}")
        return 0
    except Failure as e:
        print(f"FAIL: {e}", file=sys.stderr)
        return 1
    finally:
        if gui and gui.poll() is None:
            gui.kill()
            gui.wait()
        log = os.path.join(work, "sinew-gui.log")
        if os.path.exists(log):
            text = open(log, errors="replace").read().strip()
            if text:
                print("sinew-gui said:\n" + text, file=sys.stderr)
        desktop.close()


if __name__ == "__main__":
    sys.exit(main())
