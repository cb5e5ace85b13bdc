"""urplan.arm_status against a fake controller's RTDE interface on 127.0.0.1 (written here, in
Python, independently of urplan's C++ client), and export_urscript's start guard options."""

import math
import re
import socket
import struct
import threading

import pytest

import urplan
from conftest import SEED_PROBLEM, SOURCE_DIR


def package(kind, payload=b""):
    return struct.pack(">HB", len(payload) + 3, ord(kind)) + payload


class FakeRtde:
    """One RTDE session on a thread: V, v, O, S (then data packages), P."""

    def __init__(self, q, tcp, accept_version=True,
                 types=b"VECTOR6D,VECTOR6D,UINT32,INT32,INT32"):
        self.q, self.tcp = q, tcp
        self.accept_version, self.types = accept_version, types
        self.requests = []
        self.server = socket.socket()
        self.server.bind(("127.0.0.1", 0))
        self.server.listen(1)
        self.server.settimeout(20)
        self.port = self.server.getsockname()[1]
        self.thread = threading.Thread(target=self.serve, daemon=True)
        self.thread.start()

    def serve(self):
        try:
            conn, _ = self.server.accept()
        except OSError:
            return
        buf = b""
        with conn:
            while True:
                while len(buf) < 3 or len(buf) < struct.unpack(">H", buf[:2])[0]:
                    chunk = conn.recv(4096)
                    if not chunk:
                        return
                    buf += chunk
                size = struct.unpack(">H", buf[:2])[0]
                kind, payload, buf = chr(buf[2]), buf[3:size], buf[size:]
                self.requests.append(kind)
                if kind == "V":
                    ok = self.accept_version and payload == b"\x00\x02"
                    conn.sendall(package("V", bytes([1 if ok else 0])))
                elif kind == "v":
                    conn.sendall(package("v", struct.pack(">4I", 5, 12, 1, 99)))
                elif kind == "O":
                    msg = b"hello from the fake"
                    src = b"fake"
                    text = bytes([len(msg)]) + msg + bytes([len(src)]) + src + b"\x02"
                    conn.sendall(package("M", text) + package("O", b"\x03" + self.types))
                elif kind == "S":
                    data = (b"\x03" + struct.pack(">12d", *(list(self.q) + list(self.tcp)))
                            + struct.pack(">Iii", 2, 7, 1))  # playing, running, normal
                    conn.sendall(package("S", b"\x01") + package("U", data) * 2)
                elif kind == "P":
                    conn.sendall(package("P", b"\x01"))

    def close(self):
        self.thread.join(timeout=20)
        self.server.close()


Q = [-2.6179938779914944, -1.3962634015954636, 1.3089969389957472, -1.4835298641951802,
     -1.5707963267948966, 0.0]
TCP = [0.43, 0.37, 0.29, 0.1, 3.1, 0.0]


def test_arm_status_reads_the_joints_and_the_tcp_pose():
    fake = FakeRtde(Q, TCP)
    status = urplan.arm_status("127.0.0.1", port=fake.port, timeout=5.0)
    fake.close()
    assert fake.requests == ["V", "v", "O", "S", "P"]
    assert status["actual_q"] == Q  # bit for bit
    assert status["actual_TCP_pose"] == TCP
    assert status["actual_q_deg"] == pytest.approx([math.degrees(x) for x in Q], abs=1e-12)
    assert status["controller_version"] == "5.12.1.99"
    assert status["messages"] == ["[fake, level 2] hello from the fake"]
    assert status["runtime_state"] == "playing" and status["program_running"] is True
    assert status["robot_mode"] == "running" and status["safety_mode"] == "normal"


def test_arm_status_errors_are_controller_errors():
    fake = FakeRtde(Q, TCP, accept_version=False)
    with pytest.raises(urplan.ControllerError, match="refused RTDE protocol versions 2 and 1"):
        urplan.arm_status("127.0.0.1", port=fake.port, timeout=5.0)
    fake.close()
    fake = FakeRtde(Q, TCP, types=b"NOT_FOUND,VECTOR6D")
    with pytest.raises(urplan.ControllerError, match=r"no output 'actual_q' \(NOT_FOUND\)"):
        urplan.arm_status("127.0.0.1", port=fake.port, timeout=5.0)
    fake.close()
    with pytest.raises(urplan.InputError, match="port"):
        urplan.arm_status("127.0.0.1", port=0)


def test_export_start_guard_options():
    problem = urplan.load_problem(str(SEED_PROBLEM))
    traj = urplan.plan(problem.scene, problem.start, problem.goal, seed=2)
    text = urplan.export_urscript(problem.scene, traj)
    assert "  urplan_tolerance = 0.01\n" in text
    assert text.index("urplan_start = [") < text.index("movej(")
    wider = urplan.export_urscript(problem.scene, traj, start_tolerance=0.015)
    assert "  urplan_tolerance = 0.015\n" in wider
    none = urplan.export_urscript(problem.scene, traj, start_guard=False)
    assert "urplan_start" not in none
    assert "# start_guard: none (export --no-start-guard)" in none
    with pytest.raises(urplan.NotVerified, match="start guard lets the arm begin up to 0.3 rad") as e:
        urplan.export_urscript(problem.scene, traj, start_tolerance=0.3)
    assert e.value.report["start_guard"]["certified"] is False
    with pytest.raises(urplan.InputError, match="start_tolerance with start_guard=False"):
        urplan.export_urscript(problem.scene, traj, start_guard=False, start_tolerance=0.02)
    with pytest.raises(urplan.InputError, match="start_tolerance with bare=True"):
        urplan.export_urscript(problem.scene, traj, bare=True, start_tolerance=0.02)
    report = urplan.verify(problem.scene, traj)
    assert "start_guard" not in report  # a trajectory has no guard; a program does


TYPES = {"timestamp": "DOUBLE", "actual_q": "VECTOR6D", "target_q": "VECTOR6D",
         "actual_TCP_pose": "VECTOR6D", "runtime_state": "UINT32", "robot_mode": "INT32",
         "safety_mode": "INT32"}
MOVEJ = re.compile(r"movej\(\[([^\]]*)\]")


class PlayingController:
    """A CB3 that takes a program on its secondary port and plays it crudely on RTDE: a few
    samples at the start (playing), then the last movej's target (stopped). RTDE sessions are
    served one after another; outputs are answered by name."""

    def __init__(self, q):
        self.q, self.target = list(q), list(q)
        self.playing, self.got = 0, threading.Event()
        self.programs = []
        self.rtde, self.secondary = socket.socket(), socket.socket()
        for s in (self.rtde, self.secondary):
            s.bind(("127.0.0.1", 0))
            s.listen(2)
            s.settimeout(20)
        self.rtde_port = self.rtde.getsockname()[1]
        self.port = self.secondary.getsockname()[1]
        self.threads = [threading.Thread(target=self.serve_rtde, daemon=True),
                        threading.Thread(target=self.serve_secondary, daemon=True)]
        for t in self.threads:
            t.start()

    def serve_secondary(self):
        try:
            conn, _ = self.secondary.accept()
        except OSError:
            return
        # A program ends at its top-level "end" line (urplan keeps the socket open while it
        # follows the run) or when the client closes.
        text = b""
        while not (text.startswith(b"def ") and b"\nend\n" in text):
            chunk = conn.recv(4096)
            if not chunk:
                break
            text += chunk
        self.programs.append(text.decode())
        self.target = [float(x) for x in MOVEJ.findall(text.decode())[-1].split(",")]
        self.playing = 5
        self.got.set()
        self.conn = conn  # held open, as a controller does

    def serve_rtde(self):
        for _ in range(2):  # the pose check, then the followed run
            try:
                conn, _ = self.rtde.accept()
            except OSError:
                return
            with conn:
                self.session(conn)

    def session(self, conn):
        buf, names, clock, started = b"", [], 100.0, False
        while True:
            while len(buf) < 3 or len(buf) < struct.unpack(">H", buf[:2])[0]:
                chunk = conn.recv(4096)
                if not chunk:
                    return
                buf += chunk
            size = struct.unpack(">H", buf[:2])[0]
            kind, payload, buf = chr(buf[2]), buf[3:size], buf[size:]
            if kind == "V":
                conn.sendall(package("V", b"\x01"))
            elif kind == "v":
                conn.sendall(package("v", struct.pack(">4I", 3, 15, 7, 1)))
            elif kind == "O":
                names = payload[8:].decode().split(",")
                conn.sendall(package("O", b"\x01" + ",".join(TYPES[n] for n in names).encode()))
            elif kind == "S":
                conn.sendall(package("S", b"\x01") + self.data(names, clock))
                if "timestamp" in names:  # the followed run: play once the program is here
                    self.got.wait(20)
                    for _ in range(12):
                        clock += 0.008
                        conn.sendall(self.data(names, clock))
                        self.playing = max(0, self.playing - 1)
            elif kind == "P":
                conn.sendall(package("P", b"\x01"))

    def data(self, names, clock):
        q = self.q if self.playing else self.target
        out = b"\x01"
        for n in names:
            if n == "timestamp":
                out += struct.pack(">d", clock)
            elif n in ("actual_q", "target_q"):
                out += struct.pack(">6d", *q)
            elif n == "actual_TCP_pose":
                out += struct.pack(">6d", *TCP)
            elif n == "runtime_state":
                out += struct.pack(">I", 2 if self.playing else 1)
            else:
                out += struct.pack(">i", 7 if n == "robot_mode" else 1)
        return package("U", out)

    def close(self):
        for t in self.threads:
            t.join(timeout=20)
        self.rtde.close()
        self.secondary.close()


def test_send_follows_the_run_and_returns_the_log_as_arrays(tmp_path, problem):
    # The arm alone, a short slow move: room for the follow tube of a 10 s silence (room for a
    # busy machine: the fake is a Python thread), certified when exporting.
    arm = urplan.Scene(str(SOURCE_DIR / "mjcf" / "ur5.xml"))
    start = [math.radians(x) for x in (-150, -80, 75, -85, -90, 0)]
    goal = [math.radians(x) for x in (-155, -80, 75, -85, -90, 0)]
    traj = urplan.plan(arm, start, goal, seed=2)
    program = tmp_path / "p.script"
    with pytest.raises(urplan.InputError, match="go with follow_tube"):
        urplan.export_urscript(arm, traj, follow_silence=10.0)
    program.write_text(urplan.export_urscript(arm, traj, v=0.01, follow_tube=0.01,
                                              follow_silence=10.0))
    assert "# follow_tube: tube=0.01 silence=10 stop_deadline=0.05 decel=4;" in program.read_text()
    first = MOVEJ.findall(program.read_text())[0]
    fake = PlayingController([float(x) for x in first.split(",")])
    with pytest.warns(UserWarning, match="no --scene"):
        report = urplan.send(program, "127.0.0.1", port=fake.port, rtde_port=fake.rtde_port,
                             timeout=10.0, follow=True)
    fake.close()
    assert report["completed"] is True and report["failure"] is None
    assert report["stop_sent"] is False and report["stop_confirmed"] is False
    assert report["run"]["completed"] is True
    log = report["log"]
    assert log["actual_q"].shape == (len(log["t"]), 6) and log["target_q"].shape[1] == 6
    assert len(log["t"]) >= 5 and list(log["t"]) == sorted(log["t"])
    assert fake.programs == [program.read_text()]
    # Bad input is InputError; a refusal (nobody at the RTDE port) is ControllerError.
    with pytest.raises(urplan.InputError, match="send option"):
        urplan.send(program, "127.0.0.1", folow=True)
    with pytest.raises(urplan.InputError, match="tcp_tolerance"):
        urplan.send(program, "127.0.0.1", tcp_tolerance=float("nan"))
    closed = socket.socket()
    closed.bind(("127.0.0.1", 0))
    port = closed.getsockname()[1]
    closed.close()
    with pytest.raises(urplan.ControllerError, match="cannot read the arm's pose over RTDE"):
        urplan.send(program, "127.0.0.1", rtde_port=port)
