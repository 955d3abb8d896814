"""What a failing serial port means, in words a user can act on.

pyserial (under dynamixel_sdk) raises SerialException(errno, text) when open() fails, OSError or
SerialException when a read or write fails, and termios.error when the port vanished under a
flush (a pty whose other end closed, an adapter unplugged); the bus turns all of them into one
error with the port, the likely cause and the original message.
"""

from __future__ import annotations

import errno
import termios

import serial

PORT_EXCEPTIONS = (serial.SerialException, OSError, termios.error)
"""What pyserial and the SDK raise when the port fails (termios.error: a pty or adapter gone)."""

_NO_DEVICE = "no such device: is the USB-RS485 adapter plugged in, and is the `port` parameter right?"
_DENIED = ("permission denied: add the user to the group that owns the device (dialout on Ubuntu) "
           "and log in again, or fix the device's mode")
_GONE = "was the USB-RS485 adapter unplugged?"
_PORT_HINTS = {
    errno.ENOENT: _NO_DEVICE,
    errno.ENODEV: _NO_DEVICE,
    errno.EACCES: _DENIED,
    errno.EPERM: _DENIED,
    errno.ENXIO: f"the device is gone: {_GONE}",
    errno.EIO: f"input/output error: {_GONE}",
    errno.EBUSY: "busy: another program holds the port",
    errno.ENOTTY: "not a serial device",
}


def port_error_text(port: str, exc: BaseException) -> str:
    """What went wrong with `port`, in words a user can act on, with pyserial's own message.

    pyserial raises SerialException(errno, text) when open() fails and keeps the errno; a port that
    opens but is no terminal fails configuring it (ENOTTY inside the text only).
    """
    code = getattr(exc, "errno", None)
    if code is None and exc.args and isinstance(exc.args[0], int):  # termios.error(errno, text)
        code = exc.args[0]
    if code is None and "Inappropriate ioctl" in str(exc):
        code = errno.ENOTTY
    hint = _PORT_HINTS.get(code, "failed")
    detail = exc.args[1] if isinstance(exc, termios.error) and len(exc.args) == 2 else exc
    return f"serial port {port}: {hint} ({detail})"
