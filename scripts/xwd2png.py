#!/usr/bin/env python3
"""Converts an X window dump (xwd, ZPixmap, 24/32 bits per pixel) to PNG: xwd2png.py IN.xwd OUT.png"""
import struct
import sys

import numpy as np
from PIL import Image


def read_xwd(path):
    data = open(path, "rb").read()
    header = struct.unpack(">25I", data[:100])
    header_size, _version, _format, _depth, width, height = header[:6]
    byte_order, bits_per_pixel, bytes_per_line = header[7], header[11], header[12]
    red_mask, green_mask, blue_mask = header[14:17]
    ncolors = header[19]
    if bits_per_pixel not in (24, 32):
        raise SystemExit(f"{path}: {bits_per_pixel} bits per pixel is not supported")
    offset = header_size + 12 * ncolors
    bpp = bits_per_pixel // 8
    rows = np.frombuffer(data[offset:offset + bytes_per_line * height], dtype=np.uint8).reshape(height, bytes_per_line)
    raw = rows[:, :width * bpp].reshape(height, width, bpp).astype(np.uint32)
    if byte_order != 0:  # MSB first
        raw = raw[:, :, ::-1]
    pixels = sum(raw[:, :, i] << (8 * i) for i in range(bpp))

    def channel(mask):
        shift = (mask & -mask).bit_length() - 1
        return ((pixels & mask) >> shift).astype(np.uint8)

    return np.stack([channel(red_mask), channel(green_mask), channel(blue_mask)], axis=-1)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit("usage: xwd2png.py IN.xwd OUT.png")
    Image.fromarray(read_xwd(sys.argv[1])).save(sys.argv[2])
