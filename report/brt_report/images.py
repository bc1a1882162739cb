"""Images as numbers (OpenImageIO's Python binding, Debian python3-openimageio): what the
report computes from the renders themselves, instead of reading any tool's printed output."""

import numpy
import OpenImageIO as oiio


def read(path):
    """An image's pixels as float32 (height, width, channels); ValueError naming the file."""
    image = oiio.ImageInput.open(path)
    if not image:
        raise ValueError(f"{path}: cannot read image: {oiio.geterror()}")
    try:
        pixels = image.read_image("float")
    finally:
        image.close()
    if pixels is None:
        raise ValueError(f"{path}: cannot read pixels")
    return numpy.asarray(pixels, dtype=numpy.float32).reshape(image.spec().height, image.spec().width, -1)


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
