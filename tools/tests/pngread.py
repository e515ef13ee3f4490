"""A small PNG reader for the tests (stdlib only: zlib and struct): the
tools' tests, the Rust example check and the Python binding's tests use it.

Reads non-interlaced 8- or 16-bit grey, RGB, grey+alpha and RGBA images,
which is every PNG the tools and the library write; it is independent of
libpng, which wrote them.
"""
import struct
import zlib

_CHANNELS = {0: 1, 2: 3, 4: 2, 6: 4}


class Image:
    def __init__(self, width, height, channels, depth, rows):
        self.width, self.height, self.channels, self.depth = width, height, channels, depth
        self.rows = rows            # list of rows, each a list of samples

    def pixel(self, x, y):
        """The samples of pixel (x, y), row 0 at the top, as a tuple."""
        c = self.channels
        return tuple(self.rows[y][c * x:c * x + c])


def _paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def read(path):
    with open(path, 'rb') as f:
        return decode(f.read(), path)


def decode(data, path='PNG data'):
    """The Image of the PNG file held in `data` (bytes)."""
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        raise ValueError('%s: not a PNG file' % path)
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if zlib.crc32(kind + body) != struct.unpack('>I', data[pos + 8 + length:pos + 12 + length])[0]:
            raise ValueError('%s: bad CRC in %r' % (path, kind))
        if kind == b'IHDR':
            header = struct.unpack('>IIBBBBB', body)
        elif kind == b'IDAT':
            idat.append(body)
        elif kind == b'IEND':
            break
        pos += 12 + length
    width, height, depth, ctype, _, _, interlace = header
    if depth not in (8, 16) or ctype not in _CHANNELS or interlace:
        raise ValueError('%s: unsupported PNG (depth %d, colour type %d)' % (path, depth, ctype))
    channels = _CHANNELS[ctype]
    bpp = channels * depth // 8
    stride = width * bpp
    raw = zlib.decompress(b''.join(idat))
    rows, prev = [], bytearray(stride)
    for y in range(height):
        ftype = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if ftype == 1:
                line[i] = (line[i] + a) & 255
            elif ftype == 2:
                line[i] = (line[i] + b) & 255
            elif ftype == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ftype == 4:
                line[i] = (line[i] + _paeth(a, b, c)) & 255
            elif ftype != 0:
                raise ValueError('%s: bad filter %d' % (path, ftype))
        prev = line
        if depth == 16:
            rows.append(list(struct.unpack('>%dH' % (stride // 2), bytes(line))))
        else:
            rows.append(list(line))
    return Image(width, height, channels, depth, rows)
