"""Prometheus metrics end to end: an env server, a learner and an actor serve /metrics
(--metrics_port -1), a real Prometheus server (Debian's prometheus, started here on loopback with
a generated configuration, scraping every second) scrapes them, and the values it returns from
its query API agree with each service's GetStatus: exactly, once training has stopped (learner,
env server), and as a lower bound while it runs (actor counters)."""
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "python"))
import mpdqn  # noqa: E402
import numpy as np  # noqa: E402

BUILD = os.path.abspath(os.environ.get("MPDQN_BUILD_DIR", os.path.join(REPO, "build")))
CONFIG = os.path.join(REPO, "deploy", "configs", "platform_mpdqn.conf")
SET = "batch_size=64,initial_memory_threshold=200,epsilon_episodes=300,seed=3"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_file(path, proc, what, timeout=60, log=None):
    end = time.time() + timeout
    while time.time() < end:
        if os.path.exists(path) and open(path).read().strip():
            return int(open(path).read())
        if proc.poll() is not None:
            break
        time.sleep(0.05)
    pytest.fail(f"{what} did not start" + (":\n" + open(log).read() if log else ""))


class Cluster:
    def __init__(self, d):
        self.d, self.procs = d, []

    def start(self, name, argv):
        log = open(os.path.join(self.d, name + ".log"), "w")
        p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT)
        self.procs.append(p)
        return p

    def service(self, name, argv):
        port_file, metrics_file = (os.path.join(self.d, f"{name}.{k}") for k in ("port", "metrics"))
        p = self.start(name, argv + [f"--port_file={port_file}", "--port=0", "--metrics_port=-1",
                                     f"--metrics_port_file={metrics_file}"])
        log = os.path.join(self.d, name + ".log")
        return (p, wait_file(port_file, p, name, log=log),
                wait_file(metrics_file, p, name + " metrics", log=log))

    def stop(self):
        for p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


def query(prom, expr):
    url = f"http://127.0.0.1:{prom}/api/v1/query?" + urllib.parse.urlencode({"query": expr})
    with urllib.request.urlopen(url, timeout=10) as r:
        body = json.load(r)
    assert body["status"] == "success", body
    return body["data"]["result"]


def value(prom, expr):
    result = query(prom, expr)
    assert len(result) == 1, (expr, result)
    return float(result[0]["value"][1])


def wait_until(pred, timeout, what):
    end = time.time() + timeout
    while time.time() < end:
        if pred():
            return
        time.sleep(0.5)
    pytest.fail(f"timed out waiting for {what}")


@pytest.fixture
def cluster():
    if not shutil.which("prometheus"):
        pytest.fail("needs Debian's prometheus (apt-get install prometheus; tools/setup.sh does)")
    with tempfile.TemporaryDirectory(prefix="mpdqn-prometheus-test-") as d:
        c = Cluster(d)
        try:
            yield c
        finally:
            c.stop()


def test_prometheus_scrapes_every_role_and_agrees_with_get_status(cluster):
    c = cluster
    _, env_port, env_metrics = c.service("env", [os.path.join(BUILD, "env_server", "mpdqn-env-server")])
    _, learner_port, learner_metrics = c.service("learner", [
        os.path.join(BUILD, "learner", "service", "mpdqn-learner"), f"--config={CONFIG}",
        f"--set={SET}", f"--env_server=127.0.0.1:{env_port}"])
    actor_metrics_file = os.path.join(c.d, "actor.metrics")
    actor_status_file = os.path.join(c.d, "actor.status")
    actor = c.start("actor", [
        os.path.join(BUILD, "actor", "mpdqn-actor"), f"--config={CONFIG}", f"--set={SET}",
        f"--learner=127.0.0.1:{learner_port}", f"--env_servers=127.0.0.1:{env_port}",
        "--num_envs=4", "--actor_id=metrics-actor", "--metrics_port=-1",
        f"--metrics_port_file={actor_metrics_file}", "--status_port=0",
        f"--status_port_file={actor_status_file}"])
    actor_metrics = wait_file(actor_metrics_file, actor, "actor metrics")
    actor_status_port = wait_file(actor_status_file, actor, "actor status")

    prom = free_port()
    with open(os.path.join(c.d, "prometheus.yml"), "w") as f:
        f.write("global:\n  scrape_interval: 1s\n  scrape_timeout: 1s\nscrape_configs:\n"
                "  - job_name: mpdqn\n    static_configs:\n      - targets: "
                f"['127.0.0.1:{env_metrics}', '127.0.0.1:{learner_metrics}', '127.0.0.1:{actor_metrics}']\n")
    c.start("prometheus", ["prometheus", f"--config.file={os.path.join(c.d, 'prometheus.yml')}",
                           f"--storage.tsdb.path={os.path.join(c.d, 'tsdb')}",
                           f"--web.listen-address=127.0.0.1:{prom}"])

    def all_up():
        try:
            up = query(prom, "up")
        except OSError:
            return False
        return len(up) == 3 and all(r["value"][1] == "1" for r in up)
    wait_until(all_up, 60, "Prometheus to scrape all three targets")

    learner = mpdqn.LearnerClient(f"127.0.0.1:{learner_port}")
    wait_until(lambda: int(learner.status()["updates"]) > 200, 120, "the learner to train")

    # While the actor runs: what Prometheus scraped is at most what the actor reports now.
    import grpc
    from mpdqn.v1 import actor_service_pb2 as apb, actor_service_pb2_grpc as apb_grpc
    actor_stub = apb_grpc.ActorServiceStub(grpc.insecure_channel(f"127.0.0.1:{actor_status_port}"))
    wait_until(lambda: query(prom, "mpdqn_actor_episodes_total") and
               value(prom, "mpdqn_actor_episodes_total") > 0, 30, "actor episodes in Prometheus")
    scraped = value(prom, 'mpdqn_actor_episodes_total{actor="metrics-actor"}')
    now = actor_stub.GetStatus(apb.ActorStatusRequest(), timeout=5).episodes_submitted
    assert 0 < scraped <= now

    # A refused request, counted by kind on both sides.
    client = mpdqn.connect(f"127.0.0.1:{env_port}")
    with client.make_vec("platform", 1, seed=1) as env:
        env.reset()
        with pytest.raises(mpdqn.MpdqnError):
            env.step(np.array([7]), np.zeros((1, 3)))

    # Stop training; once the learner has run its owed updates every value is fixed.
    actor.send_signal(signal.SIGTERM)
    actor.wait(60)
    last = [-1]

    def settled():
        u = int(learner.status()["updates"])
        same, last[0] = u == last[0], u
        return same
    wait_until(settled, 60, "the learner's updates to settle")
    status = learner.status()
    env_status = client.status()
    want = {
        "mpdqn_learner_updates_total": int(status["updates"]),
        "mpdqn_learner_episodes_received_total": int(status["episodes_received"]),
        "mpdqn_learner_steps_received_total": int(status["steps_received"]),
        "mpdqn_learner_replay_size": int(status["replay_size"]),
        "mpdqn_learner_policy_version": int(status["policy_version"]),
        "mpdqn_env_steps_total": int(env_status["steps_served"]),
        "mpdqn_env_episodes_total": int(env_status["episodes_completed"]),
        "mpdqn_env_sessions_total": int(env_status["sessions_total"]),
    }
    errors = {e["kind"]: int(e["count"]) for e in env_status["errors"]}
    assert errors, env_status

    def agrees():
        try:
            return (all(value(prom, k) == v for k, v in want.items()) and
                    all(value(prom, f'mpdqn_env_refused_requests_total{{kind="{k}"}}') == v
                        for k, v in errors.items()))
        except AssertionError:
            return False
    wait_until(agrees, 20, "Prometheus' values to equal GetStatus: " + json.dumps(want))
    assert value(prom, "mpdqn_learner_q_loss") == pytest.approx(float(status["q_loss"]), rel=1e-6)
    assert value(prom, "mpdqn_learner_recent_return") == pytest.approx(float(status["recent_return"]), rel=1e-6)
    # The latency histograms: one observation per vector step / per submission.
    assert value(prom, "mpdqn_env_step_seconds_count") >= want["mpdqn_env_steps_total"] / 4
    p99 = value(prom, "histogram_quantile(0.99, mpdqn_env_step_seconds_bucket)")
    assert 0 < p99 < 5, p99
    assert value(prom, "mpdqn_learner_submit_seconds_count") > 0
    assert len(query(prom, "mpdqn_learner_actor_policy_lag")) == 1


def test_metrics_endpoint_answers_only_get_metrics_and_survives_bad_clients(cluster):
    _, _, port = cluster.service("env", [os.path.join(BUILD, "env_server", "mpdqn-env-server")])

    def raw(data, read=True):
        with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
            s.sendall(data)
            return s.recv(65536).decode(errors="replace") if read else ""
    assert raw(b"GET /nope HTTP/1.1\r\nHost: x\r\n\r\n").startswith("HTTP/1.1 404")
    assert raw(b"POST /metrics HTTP/1.1\r\nHost: x\r\n\r\n").startswith("HTTP/1.1 405")
    # An endless header: the endpoint reads 8 KiB at most, refuses it (405) and closes.
    with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
        try:
            s.sendall(b"X" * 20000)
            answer = s.recv(100)
        except OSError:
            answer = b""  # reset by the peer: closed, as wanted
        assert answer == b"" or answer.startswith(b"HTTP/1.1 405"), answer
    with socket.create_connection(("127.0.0.1", port), timeout=5):
        pass  # a client that says nothing (the 2 s read timeout frees the endpoint)
    body = raw(b"GET /metrics HTTP/1.1\r\nHost: x\r\n\r\n")
    assert body.startswith("HTTP/1.1 200") and "mpdqn_env_steps_total 0" in body, body[:300]
