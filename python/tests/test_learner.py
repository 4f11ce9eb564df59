"""LearnerClient against a real mpdqn-learner: status, watch, checkpoint, errors."""
import os

import grpc
import pytest

import mpdqn


def test_status_watch_and_checkpoint(learner):
    lc = mpdqn.LearnerClient(learner.target)
    s = lc.status()
    assert s["algorithm"] == "mpdqn" and s["domain"] == "platform"
    assert int(s["updates"]) == 0 and s["errors"] == []
    seen = list(lc.watch(interval_s=0.1, count=3))
    assert len(seen) == 3 and float(seen[-1]["uptime_s"]) >= float(seen[0]["uptime_s"])
    c = lc.checkpoint()
    assert os.path.exists(c["path"]) and c["updates"] == 0
    with mpdqn.LearnerClient(learner.target) as again:
        assert again.checkpoint()["path"] == c["path"]  # within a second: the same checkpoint


def test_errors_carry_the_grpc_code():
    with pytest.raises(mpdqn.MpdqnError) as e:
        mpdqn.LearnerClient("127.0.0.1:1", timeout_s=2).status()
    assert e.value.code in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.DEADLINE_EXCEEDED)
    with pytest.raises(ValueError):
        mpdqn.LearnerClient("127.0.0.1:1", tls_cert="x.pem")  # a certificate without its key
