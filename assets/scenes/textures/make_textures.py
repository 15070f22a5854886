#!/usr/bin/env python3
"""Writes the textures the effect scenes use (run from this folder): checker.png, 64 x 64 texels
of 8 x 8 squares in two greys, a floor that shows how a texture tiles and filters. Python's
standard library only (zlib for the PNG's deflate stream)."""
import struct
import zlib

def png(path, width, height, rgb):
    """An 8-bit RGB PNG of rgb(x, y) -> (r, g, b), row 0 at the top."""
    raw = b"".join(b"\0" + bytes(c for x in range(width) for c in rgb(x, y)) for y in range(height))
    chunk = lambda kind, data: (struct.pack(">I", len(data)) + kind + data +
                                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) +
                chunk(b"IEND", b""))

def checker(x, y, square=8):
    return (225, 222, 210) if ((x // square) + (y // square)) % 2 == 0 else (60, 64, 80)

png("checker.png", 64, 64, checker)
