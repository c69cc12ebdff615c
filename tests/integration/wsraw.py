"""A websocket client on a raw socket for the probe tests: it sends exactly the bytes a case
asks for (unmasked, fragmented, reserved bits, bad opcodes, bad close payloads, handshakes
with missing or wrong headers) and reports what the server did: its HTTP status, the frames
it sent, its close code and reason, or that it dropped the TCP connection."""
import base64
import os
import socket
import struct
import time

SUBPROTOCOL = "mmsim.v1"


def handshake_request(port, path="/ws", headers=None, drop=()):
    """the bytes of an upgrade request; headers override or add, drop removes by name"""
    h = {"Host": f"127.0.0.1:{port}", "Upgrade": "websocket", "Connection": "Upgrade",
         "Sec-WebSocket-Key": base64.b64encode(os.urandom(16)).decode(),
         "Sec-WebSocket-Version": "13", "Sec-WebSocket-Protocol": SUBPROTOCOL}
    h.update(headers or {})
    lines = [f"GET {path} HTTP/1.1"] + [f"{k}: {v}" for k, v in h.items() if k not in drop]
    return ("\r\n".join(lines) + "\r\n\r\n").encode()


def http_exchange(port, raw, timeout=5.0, settle=0.3):
    """send raw bytes; everything the server sends until it closes or is silent for settle s
    after having answered (None status if it sent nothing). Returns (status, bytes, closed)."""
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    out, closed = b"", False
    try:
        s.sendall(raw)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            s.settimeout(settle if out else max(0.05, deadline - time.monotonic()))
            try:
                chunk = s.recv(1 << 16)
            except socket.timeout:
                if out:
                    break
                continue
            except ConnectionResetError:
                closed = True
                break
            if not chunk:
                closed = True
                break
            out += chunk
    finally:
        s.close()
    status = None
    if out.startswith(b"HTTP/1."):
        status = int(out.split(b" ", 2)[1])
    return status, out, closed


def frame(opcode, payload=b"", fin=True, mask=True, rsv=0, key=None, length=None):
    """one frame; length overrides the length field (for lying headers)"""
    b0 = (0x80 if fin else 0) | (rsv << 4) | opcode
    n = len(payload) if length is None else length
    mbit = 0x80 if mask else 0
    if n < 126:
        head = struct.pack("!BB", b0, mbit | n)
    elif n < 65536:
        head = struct.pack("!BBH", b0, mbit | 126, n)
    else:
        head = struct.pack("!BBQ", b0, mbit | 127, n)
    if not mask:
        return head + payload
    key = os.urandom(4) if key is None else key
    return head + key + bytes(c ^ key[i % 4] for i, c in enumerate(payload))


def close_payload(code=None, reason=b""):
    return b"" if code is None else struct.pack("!H", code) + reason


class RawWs:
    """An open websocket on a plain socket; the server's frames are parsed as they come."""

    def __init__(self, port, path="/ws", query="", timeout=5.0):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=timeout)
        self.buf = b""
        self.sock.sendall(handshake_request(port, path + query))
        while b"\r\n\r\n" not in self.buf:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise AssertionError("connection closed during the handshake")
            self.buf += chunk
        head, _, self.buf = self.buf.partition(b"\r\n\r\n")
        if not head.startswith(b"HTTP/1.1 101"):
            raise AssertionError(f"handshake refused: {head[:80]!r}")

    def send(self, data):
        try:
            self.sock.sendall(data)
            return True
        except (BrokenPipeError, ConnectionResetError):
            return False

    def _frame(self, deadline):
        """(opcode, payload, fin) of the next server frame, or None if the TCP connection ended"""
        while True:
            if len(self.buf) >= 2:
                b0, b1 = self.buf[0], self.buf[1]
                n, off = b1 & 0x7F, 2
                if n == 126 and len(self.buf) >= 4:
                    n, off = struct.unpack("!H", self.buf[2:4])[0], 4
                elif n == 127 and len(self.buf) >= 10:
                    n, off = struct.unpack("!Q", self.buf[2:10])[0], 10
                elif n >= 126:
                    off = None
                if off is not None and len(self.buf) >= off + n:
                    if b1 & 0x80:
                        raise AssertionError("the server sent a masked frame")
                    payload = self.buf[off:off + n]
                    self.buf = self.buf[off + n:]
                    return b0 & 0x0F, payload, bool(b0 & 0x80)
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("no frame from the server")
            self.sock.settimeout(left)
            try:
                chunk = self.sock.recv(1 << 16)
            except socket.timeout:
                raise TimeoutError("no frame from the server")
            except ConnectionResetError:
                return None
            if not chunk:
                return None
            self.buf += chunk

    def message(self, timeout):
        """the next text payload (decoded), or None after a close, EOF or timeout s"""
        deadline = time.monotonic() + timeout
        while True:
            try:
                f = self._frame(deadline)
            except TimeoutError:
                return None
            if f is None or f[0] == 8:
                return None
            if f[0] == 1:
                return f[1].decode()

    def messages(self, seconds):
        """text payloads (decoded) received within seconds, until a close or EOF"""
        out, deadline = [], time.monotonic() + seconds
        while True:
            try:
                f = self._frame(deadline)
            except TimeoutError:
                return out
            if f is None or f[0] == 8:
                return out
            if f[0] == 1:
                out.append(f[1].decode())

    def outcome(self, timeout=5.0):
        """how the server ended the connection: ("close", code or None, reason) after its close
        frame, ("drop", None, b"") when the TCP connection ended without one, ("open", ...)
        when it did neither within timeout; pongs and messages before are collected in
        self.seen as (opcode, payload)"""
        self.seen = []
        deadline = time.monotonic() + timeout
        while True:
            try:
                f = self._frame(deadline)
            except TimeoutError:
                return ("open", None, b"")
            if f is None:
                return ("drop", None, b"")
            op, payload, _ = f
            if op == 8:
                code = struct.unpack("!H", payload[:2])[0] if len(payload) >= 2 else None
                self.send(frame(8, payload[:2]))
                return ("close", code, payload[2:])
            self.seen.append((op, payload))

    def close(self):
        try:
            self.sock.close()
        except OSError:
            pass
