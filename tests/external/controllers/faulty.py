"""A controller that misbehaves on purpose, for the fault tests (tests/external).

faulty.py MODE [FRAME] [MARKER]: answers hello and frames as a straight
controller (0.3, 0) until frame FRAME (default 2), then does MODE:
  hang          never answers
  exit          exits with status 3, after a line on stderr
  kill          kills itself with SIGKILL
  garbage       writes bytes that are no message
  out_of_order  answers with the wrong sequence number
  nan           answers v = NaN
  bad_ready     (at hello) answers ready without a protocol field
  slow_start    (at hello) sleeps 60 s before ready
As a segmenter (hello's role), it answers masks of the frame's size and
then does MODE:
  mask_size     a mask of 2 x 2
  mask_values   a mask holding a 7
MARKER is ignored: the tests look for it among running processes.
"""

import math
import os
import signal
import socket
import sys
import time

import numpy as np

from lavender.external import COMMAND, FRAME, HELLO, MASK, READY, pack_message, read_message

mode = sys.argv[1]
at = int(sys.argv[2]) if len(sys.argv) > 2 else 2
sock = socket.socket(fileno=int(os.environ["LAVENDER_SOCKET"]))
print(f"faulty controller: {mode} at frame {at}", file=sys.stderr, flush=True)

while True:
    msg = read_message(sock)
    if msg is None:
        sys.exit(0)
    kind, seq, fields = msg
    if kind == HELLO:
        size = (fields["height"], fields["width"])
        segmenter = fields["role"] == "segmenter"
        if mode == "bad_ready":
            sock.sendall(pack_message(READY, 0, [("name", "faulty")]))
        elif mode == "slow_start":
            time.sleep(60)
        else:
            sock.sendall(pack_message(READY, 0, [("protocol", 1)]))
        continue
    if kind != FRAME:
        continue
    if segmenter:
        mask = np.zeros(size, np.uint8)
        if seq >= at and mode == "mask_size":
            mask = np.zeros((2, 2), np.uint8)
        elif seq >= at and mode == "mask_values":
            mask[0, 0] = 7
        sock.sendall(pack_message(MASK, seq, [("mask", mask)]))
        continue
    if seq < at:
        sock.sendall(pack_message(COMMAND, seq, [("v", 0.3), ("omega", 0.0)]))
        continue
    if mode == "hang":
        time.sleep(3600)
    elif mode == "exit":
        print("faulty controller: giving up", file=sys.stderr, flush=True)
        sys.exit(3)
    elif mode == "kill":
        os.kill(os.getpid(), signal.SIGKILL)
    elif mode == "garbage":
        sock.sendall(b"this is not a message, not at all")
        time.sleep(3600)
    elif mode == "out_of_order":
        sock.sendall(pack_message(COMMAND, seq + 7, [("v", 0.3), ("omega", 0.0)]))
        time.sleep(3600)
    elif mode == "nan":
        sock.sendall(pack_message(COMMAND, seq, [("v", math.nan), ("omega", 0.0)]))
        time.sleep(3600)
