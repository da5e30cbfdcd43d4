"""A trained tanh network as plain arrays: evaluated with numpy, stored without pickle.

torch trains the IK networks; answering with one needs only a few matrix products, so a plan
from a cached network never imports torch (1.7-3.4 s of a fresh process on this machine). The
arrays are what the torch module holds, in float32 as it computes.
"""

from __future__ import annotations

import io
import zipfile
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.lib.npyio import NpzFile

__all__ = ["TanhMLP"]


@dataclass(frozen=True, eq=False)
class TanhMLP:
    """``offset + W_k tanh(... tanh(W_1 (x - mean) / scale + b_1) ...) + b_k``.

    Attributes:
        weights: per layer, its (out, in) matrix.
        biases: per layer, its (out,) vector.
        mean, scale: (in,) the input's normalisation.
        offset: (out,) added to the last layer.
    """

    weights: tuple[np.ndarray, ...]
    biases: tuple[np.ndarray, ...]
    mean: np.ndarray
    scale: np.ndarray
    offset: np.ndarray

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """(n, in) inputs to (n, out) outputs, computed in float32."""
        h = (np.asarray(x, dtype=np.float32) - self.mean) / self.scale
        last = len(self.weights) - 1
        for k, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            h = h @ w.T + b
            if k < last:
                h = np.tanh(h)
        return h + self.offset

    @classmethod
    def from_layers(cls, linears: Iterable[Any], mean: Any = None, scale: Any = None, offset: Any = None) -> TanhMLP:
        """From a trained module's linear layers (anything with ``weight`` and ``bias`` tensors,
        tanh between them, as ``nn.Sequential(Linear, Tanh, ..., Linear)`` holds them)."""
        layers = [(_array(m.weight), _array(m.bias)) for m in linears]
        width_in, width_out = layers[0][0].shape[1], layers[-1][0].shape[0]
        return cls(
            tuple(w for w, _ in layers),
            tuple(b for _, b in layers),
            _array(mean) if mean is not None else np.zeros(width_in, np.float32),
            _array(scale) if scale is not None else np.ones(width_in, np.float32),
            _array(offset) if offset is not None else np.zeros(width_out, np.float32),
        )

    def to_bytes(self) -> bytes:
        """An .npz archive of the arrays (no pickled objects)."""
        arrays = {"mean": self.mean, "scale": self.scale, "offset": self.offset}
        for k, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            arrays[f"weight{k}"], arrays[f"bias{k}"] = w, b
        buffer = io.BytesIO()
        np.savez(buffer, allow_pickle=False, **arrays)
        return buffer.getvalue()

    @classmethod
    def from_bytes(cls, data: bytes) -> TanhMLP:
        """Read :meth:`to_bytes`' archive; raises ValueError on anything else (a damaged or
        foreign file: not an archive, a plain array, missing or misshapen layers)."""
        try:
            loaded = np.load(io.BytesIO(data), allow_pickle=False)
        except (OSError, EOFError, ValueError, zipfile.BadZipFile) as err:
            raise ValueError(f"not an archive of arrays ({err})") from None
        if not isinstance(loaded, NpzFile):
            raise ValueError("a single array, not an archive of layers")
        with loaded as archive:
            count = sum(1 for name in archive.files if name.startswith("weight"))
            try:
                weights = tuple(archive[f"weight{k}"].astype(np.float32) for k in range(count))
                biases = tuple(archive[f"bias{k}"].astype(np.float32) for k in range(count))
                mlp = cls(weights, biases, *(archive[n].astype(np.float32) for n in ("mean", "scale", "offset")))
            except (KeyError, ValueError, OSError, zipfile.BadZipFile) as err:
                raise ValueError(f"an archive without its layers ({err})") from None
        mlp.check()
        return mlp

    def __post_init__(self) -> None:
        # Shared by every thread that plans with it: nothing may write into it.
        for array in (*self.weights, *self.biases, self.mean, self.scale, self.offset):
            array.setflags(write=False)

    def check(self) -> None:
        """Raise ValueError where the layers do not chain (a damaged or foreign file)."""
        if not self.weights:
            raise ValueError("no layers")
        if any(a.ndim != 1 for a in (self.mean, self.scale, self.offset)):
            raise ValueError("normalisation or offset is not a vector")
        width = self.mean.shape[0]
        for w, b in zip(self.weights, self.biases, strict=True):
            if w.ndim != 2 or w.shape[1] != width or b.shape != (w.shape[0],):
                raise ValueError(f"a layer of shape {w.shape} (bias {b.shape}) after width {width}")
            width = w.shape[0]
        if self.scale.shape != self.mean.shape or self.offset.shape != (width,):
            raise ValueError("normalisation or offset of the wrong width")


def _array(value: Any) -> np.ndarray:
    """A tensor's (or array's, or sequence's) values as a float32 array."""
    if hasattr(value, "detach"):
        value = value.detach().cpu().numpy()
    return np.array(value, dtype=np.float32)
