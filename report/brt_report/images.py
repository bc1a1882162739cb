"""Images as numbers (OpenImageIO's Python binding, Debian python3-openimageio): what the
report computes from the renders themselves, instead of reading any tool's printed output."""

import numpy
import OpenImageIO as oiio


def read(path):
    """An image's colour as float32 (height, width, channels): R, G, B where the file names
    them (brt-render's images also carry object_id and Z, which are not colour), else every
    channel; ValueError naming the file."""
    image = oiio.ImageInput.open(path)
    if not image:
        raise ValueError(f"{path}: cannot read image: {oiio.geterror()}")
    try:
        spec = image.spec()
        pixels = image.read_image("float")
    finally:
        image.close()
    if pixels is None:
        raise ValueError(f"{path}: cannot read pixels")
    x = numpy.asarray(pixels, dtype=numpy.float32).reshape(spec.height, spec.width, -1)
    names = list(spec.channelnames)
    if all(c in names for c in ("R", "G", "B")):
        x = x[:, :, [names.index(c) for c in ("R", "G", "B")]]
    return x


def size(path):
    """(width, height) from the file's header."""
    image = oiio.ImageInput.open(path)
    if not image:
        raise ValueError(f"{path}: cannot read image: {oiio.geterror()}")
    spec = image.spec()
    image.close()
    return spec.width, spec.height


def stats(path):
    """NaN and Inf counts and the largest finite value of an image."""
    x = read(path)
    finite = x[numpy.isfinite(x)]
    return {"nan": int(numpy.isnan(x).sum()), "inf": int(numpy.isinf(x).sum()),
            "max": float(finite.max()) if finite.size else float("nan")}


def relative_difference(image, reference):
    """sqrt(sum (a - b)^2 / sum b^2) over every pixel and channel (RGB)."""
    a, b = read(image)[..., :3].astype(numpy.float64), read(reference)[..., :3].astype(numpy.float64)
    if a.shape != b.shape:
        raise ValueError(f"{image} is {a.shape[1]}x{a.shape[0]}, {reference} is {b.shape[1]}x{b.shape[0]}")
    ref = float((b * b).sum())
    return float(numpy.sqrt(((a - b) ** 2).sum() / ref)) if ref > 0 else float("inf")


def mean(path):
    """The mean over every pixel and channel (RGB), summed over the channels."""
    return float(read(path)[..., :3].astype(numpy.float64).mean(axis=(0, 1)).sum())
