"""pip install ./python — the mpdqn Python client. Its gRPC stubs are generated from ../proto
(protoc + grpc_python_plugin) when the package is built. Depends on grpcio, protobuf and numpy
(Debian: python3-grpcio, python3-protobuf, python3-numpy)."""
import os
import sys

from setuptools import setup
from setuptools.command.build_py import build_py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import generate_stubs  # noqa: E402


class BuildWithStubs(build_py):
    def run(self):
        generate_stubs.generate()
        super().run()


setup(
    name="mpdqn",
    version="0.1.0",
    description="Python client of the mpdqn env servers and learner (gRPC)",
    packages=["mpdqn", "mpdqn.v1"],
    python_requires=">=3.9",
    install_requires=["grpcio", "protobuf", "numpy"],
    cmdclass={"build_py": BuildWithStubs},
)
