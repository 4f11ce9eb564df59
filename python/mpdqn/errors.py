"""The exception every call of the client raises for a server's or the transport's error."""
import grpc

# google.rpc.Code values (the `code` of a RequestError inside a session stream) → grpc.StatusCode.
_CODES = {c.value[0]: c for c in grpc.StatusCode}


class MpdqnError(Exception):
    """A refused request or a failed call: `code` (grpc.StatusCode) and the server's `message`."""

    def __init__(self, code, message):
        self.code = code
        self.message = message
        super().__init__(f"{code.name}: {message}")

    @staticmethod
    def from_rpc(error):
        return MpdqnError(error.code(), error.details() or str(error))

    @staticmethod
    def from_request_error(error):
        return MpdqnError(_CODES.get(error.code, grpc.StatusCode.UNKNOWN), error.message)
