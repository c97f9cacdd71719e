"""``gltf``: ``<stem>.glb``, a head with ARKit-named morph targets, animated.

One animation, ``paraface``: a ``weights`` channel (one key per frame, LINEAR, targets in the
mesh's order, values from ``arkit_curves``, and ``tongueLeft``/``tongueRight`` from the
``tongue_left``/``tongue_right`` channels) and ``rotation`` channels for the nodes ``Head``,
``LeftEye`` and ``RightEye``. By default the head is paraface's own (head_mesh.py); with
``options.mesh`` it is the user's ``.glb``, animated by its targets' names: it must have every
ARKit target that speech drives (:data:`~paraface.export.head_mesh.SPEECH_TARGETS`: the
lids, gaze, brows, jaw, tongue and mouth shapes), and the expression shapes (squints,
sneers, frowns, dimples, shrugs) and ``tongueLeft``/``tongueRight`` are animated if it has
them, so a rig made for speech alone still loads.

Rotations. glTF is right-handed, +Y up, the face looking along +Z, so +X is the character's
own left. Chin up is a turn about -X, a turn to the own left one about +Y, a tilt to the own
left one about -Z. The delta is yaw · pitch · roll (turn, then nod about the turned side axis,
then tilt about the turned forward axis) and is applied in the scene's axes on top of each
node's rest pose: local = P⁻¹ · delta · P · rest, P being the parent's rest rotation in the
scene, so a rig whose bones point elsewhere still nods about the scene's side axis. Eye angles
are relative to the head, as ARKit's are.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pygltflib as gl

from paraface.errors import InputError
from paraface.export.arkit import BLENDSHAPES, arkit_curves
from paraface.export.head_mesh import SPEECH_TARGETS, TONGUE_TARGETS, Head, Surface, build_head
from paraface.export.model import ExportOptions, Outputs
from paraface.performance import Performance
from paraface.synthesis.model import Animation

ANIMATION = "paraface"
ROTATED = frozenset({"Head", "LeftEye", "RightEye"})  # nodes, named like their curves
WEIGHTS = frozenset({*BLENDSHAPES, *TONGUE_TARGETS})  # the morph targets animated by name
_KIND = {np.float32: gl.FLOAT, np.uint16: gl.UNSIGNED_SHORT, np.uint32: gl.UNSIGNED_INT}


def export_gltf(performance: Performance, options: ExportOptions) -> Outputs:
    animation = performance.animation
    curves = target_curves(animation, mirror=options.mirror)
    times = animation.times_s
    if options.mesh is None:
        document, blob = _own_head(_head())
    else:
        document, blob = _user_mesh(Path(options.mesh))
    _animate(document, blob, times, curves)
    # glTF has no frame rate: the rate and length of the take, for importers that set the
    # scene by them (paraface/blender/import_gltf.py)
    document.asset.extras = {"paraface": {"fps": animation.fps, "frames": int(times.size)}}
    document.set_binary_blob(bytes(blob.data))
    return {"glb": b"".join(document.save_to_bytes())}


def target_curves(animation: Animation, *, mirror: bool = False) -> dict[str, np.ndarray]:
    """Every ARKit curve and the tongue's sideways targets, Left and Right swapped if
    ``mirror`` (as ``arkit_curves`` swaps its own)."""
    curves = arkit_curves(animation, mirror=mirror)
    sideways = {name: animation.channels[channel] for name, channel in TONGUE_TARGETS.items()}
    if mirror:
        sideways = dict(zip(sideways, reversed(sideways.values()), strict=True))
    return curves | sideways


@cache
def _head() -> Head:
    return build_head()


class _Blob:
    """The binary chunk being written: each array becomes a bufferView and an accessor."""

    def __init__(self, document: gl.GLTF2, buffer: int, data: bytes = b"") -> None:
        self.document, self.buffer, self.data = document, buffer, bytearray(data)

    def view(self, array: np.ndarray, target: int | None = None) -> int:
        self.data += b"\0" * (-len(self.data) % 4)
        raw = np.ascontiguousarray(array).tobytes()
        self.document.bufferViews.append(
            gl.BufferView(
                buffer=self.buffer, byteOffset=len(self.data), byteLength=len(raw), target=target
            )
        )
        self.data += raw
        return len(self.document.bufferViews) - 1

    def accessor(
        self, array: np.ndarray, kind: str, *, target: int | None = None, bounds: bool = False
    ) -> int:
        return self._add(array, kind, bounds, bufferView=self.view(array, target))

    def sparse(self, array: np.ndarray, kind: str) -> int:
        """Only the rows that are not zero: a morph target moves a small part of the face."""
        rows = np.flatnonzero(np.any(array != 0, axis=1))
        rows = rows.astype(np.uint16 if len(array) < 65536 else np.uint32)
        sparse = gl.Sparse(
            count=len(rows),
            indices=gl.AccessorSparseIndices(
                bufferView=self.view(rows), componentType=_KIND[rows.dtype.type]
            ),
            values=gl.AccessorSparseValues(bufferView=self.view(array[rows])),
        )
        return self._add(array, kind, True, sparse=sparse, byteOffset=None)  # no bufferView

    def _add(self, array: np.ndarray, kind: str, bounds: bool, **where) -> int:
        rows = array.reshape(len(array), -1)
        self.document.accessors.append(
            gl.Accessor(
                componentType=_KIND[array.dtype.type],
                count=len(array),
                type=kind,
                min=rows.min(axis=0).tolist() if bounds else None,
                max=rows.max(axis=0).tolist() if bounds else None,
                **where,
            )
        )
        return len(self.document.accessors) - 1


def _own_head(head: Head) -> tuple[gl.GLTF2, _Blob]:
    document = gl.GLTF2(asset=gl.Asset(version="2.0", generator="paraface"))
    document.buffers.append(gl.Buffer())
    blob = _Blob(document, 0)
    document.materials.append(
        gl.Material(
            name="paraface",
            pbrMetallicRoughness=gl.PbrMetallicRoughness(metallicFactor=0.0, roughnessFactor=0.7),
        )
    )
    face = _mesh(document, blob, "Face", head.face)
    eye = _mesh(document, blob, "Eye", head.eye)
    document.nodes = [
        gl.Node(name="Head", mesh=face, children=[1, 2]),
        *(
            gl.Node(name=name, mesh=eye, translation=head.eye_centres[name].tolist())
            for name in ("LeftEye", "RightEye")
        ),
    ]
    document.scenes = [gl.Scene(name="paraface", nodes=[0])]
    document.scene = 0
    return document, blob


def _mesh(document: gl.GLTF2, blob: _Blob, name: str, surface: Surface) -> int:
    vertices = gl.ARRAY_BUFFER
    attributes = gl.Attributes(
        POSITION=blob.accessor(surface.positions, gl.VEC3, target=vertices, bounds=True),
        NORMAL=blob.accessor(surface.normals, gl.VEC3, target=vertices),
        COLOR_0=blob.accessor(surface.colors, gl.VEC3, target=vertices),
    )
    targets = [
        gl.Attributes(POSITION=blob.sparse(move, gl.VEC3)) for move in surface.targets.values()
    ]
    primitive = gl.Primitive(
        attributes=attributes,
        indices=blob.accessor(surface.indices, gl.SCALAR, target=gl.ELEMENT_ARRAY_BUFFER),
        material=0,
        targets=targets or None,
    )
    extras = {"targetNames": list(surface.targets)} if targets else {}
    weights = [0.0] * len(targets) if targets else None
    document.meshes.append(
        gl.Mesh(name=name, primitives=[primitive], weights=weights, extras=extras)
    )
    return len(document.meshes) - 1


def _user_mesh(path: Path) -> tuple[gl.GLTF2, _Blob]:
    """The user's glb, with every driven ARKit target present somewhere, else an InputError."""
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(str(path), f"cannot read: {exc.strerror or exc}") from exc
    if data[:4] != b"glTF" or data[4:8] != (2).to_bytes(4, "little"):
        raise InputError(str(path), "not a valid .glb file (no glTF 2.0 binary header)")
    try:
        document = gl.GLTF2.load_from_bytes(data)
    except Exception as exc:  # any malformed chunk or JSON
        raise InputError(str(path), f"not a valid .glb file ({exc})") from exc
    for accessor in document.accessors:  # pygltflib reads a missing byteOffset as 0
        if accessor.bufferView is None:
            accessor.byteOffset = None  # which glTF forbids on an accessor without a bufferView
    present = {name for names in _target_names(document).values() for name in names}
    missing = [name for name in SPEECH_TARGETS if name not in present]
    if missing:
        raise InputError(str(path), f"missing ARKit morph targets: {', '.join(missing)}")
    for node in document.nodes:
        if node.name in ROTATED and node.matrix is not None:
            if not np.allclose(node.matrix, np.eye(4).ravel()):
                raise InputError(
                    str(path), f"node {node.name} has a matrix: animated nodes need TRS"
                )
            node.matrix = None  # glTF forbids a matrix on an animated node, even the identity
    chunk = [i for i, b in enumerate(document.buffers) if b.uri is None]
    if not chunk:
        document.buffers.append(gl.Buffer())
        chunk = [len(document.buffers) - 1]
    return document, _Blob(document, chunk[0], document.binary_blob() or b"")


def _target_names(document: gl.GLTF2) -> dict[int, list[str]]:
    """Meshes (by index) whose ``extras.targetNames`` include an ARKit name."""
    found = {}
    for index, mesh in enumerate(document.meshes):
        extras = mesh.extras if isinstance(mesh.extras, dict) else {}
        names = extras.get("targetNames") or []
        if any(name in BLENDSHAPES for name in names):
            found[index] = [str(name) for name in names]
    return found


def _animate(
    document: gl.GLTF2, blob: _Blob, times: np.ndarray, curves: dict[str, np.ndarray]
) -> None:
    """Put the ``paraface`` animation first: weights for every ARKit mesh node, rotations
    for the Head and eye nodes there are."""
    keys = blob.accessor(times.astype(np.float32), gl.SCALAR, bounds=True)
    animation = gl.Animation(name=ANIMATION)
    meshes = _target_names(document)
    for index, node in enumerate(document.nodes):
        if node.mesh in meshes:
            names = meshes[node.mesh]
            rest = document.meshes[node.mesh].weights or [0.0] * len(names)
            columns = [
                curves[n] if n in WEIGHTS else np.full(times.size, rest[i])
                for i, n in enumerate(names)
            ]
            values = np.stack(columns, axis=1).astype(np.float32).ravel()  # key-major
            _channel(document, blob, animation, keys, values, index, "weights")
    parents = _parents(document)
    for index, node in enumerate(document.nodes):
        if node.name in ROTATED:
            delta = _delta(curves, node.name)
            above = _scene_rotation(document, parents, parents.get(index))
            rest = np.array(node.rotation or [0.0, 0.0, 0.0, 1.0])
            local = _mul(_mul(_mul(_conj(above), delta), above), rest)
            _channel(document, blob, animation, keys, local.astype(np.float32), index, "rotation")
    # first, since viewers play a file's first clip; a clip of the same name (a paraface
    # output given as the rig) is replaced, the rig's own clips are kept after it
    document.animations = [animation, *(a for a in document.animations if a.name != ANIMATION)]


def _channel(document, blob, animation, keys, values, node: int, path: str) -> None:
    kind = gl.SCALAR if path == "weights" else gl.VEC4
    animation.samplers.append(
        gl.AnimationSampler(input=keys, output=blob.accessor(values, kind), interpolation="LINEAR")
    )
    animation.channels.append(
        gl.AnimationChannel(
            sampler=len(animation.samplers) - 1,
            target=gl.AnimationChannelTarget(node=node, path=path),
        )
    )


# --- rotations (quaternions x, y, z, w; arrays of shape (..., 4)) -------------------------


def _delta(curves: dict[str, np.ndarray], prefix: str) -> np.ndarray:
    """Turn, nod and tilt (canonical degrees) as one scene-axis rotation per frame."""
    yaw, pitch, roll = (np.radians(curves[f"{prefix}{a}"]) for a in ("Yaw", "Pitch", "Roll"))
    return _mul(_mul(_axis(1, yaw), _axis(0, -pitch)), _axis(2, -roll))


def _axis(axis: int, angle: np.ndarray) -> np.ndarray:
    q = np.zeros((angle.size, 4))
    q[:, axis] = np.sin(angle / 2.0)
    q[:, 3] = np.cos(angle / 2.0)
    return q


def _mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
    av, aw, bv, bw = a[..., :3], a[..., 3:], b[..., :3], b[..., 3:]
    vector = aw * bv + bw * av + np.cross(av, bv)
    scalar = aw * bw - np.sum(av * bv, axis=-1, keepdims=True)
    return np.concatenate([vector, scalar], axis=-1)


def _conj(q: np.ndarray) -> np.ndarray:
    return q * np.array([-1.0, -1.0, -1.0, 1.0])


def _parents(document: gl.GLTF2) -> dict[int, int]:
    return {child: i for i, node in enumerate(document.nodes) for child in node.children or []}


def _scene_rotation(document: gl.GLTF2, parents: dict[int, int], index: int | None) -> np.ndarray:
    """The rest rotation of node ``index`` in the scene's axes (identity for the root)."""
    q = np.array([0.0, 0.0, 0.0, 1.0])
    while index is not None:
        node = document.nodes[index]
        q = _mul(_node_rotation(node), q)
        index = parents.get(index)
    return q


def _node_rotation(node: gl.Node) -> np.ndarray:
    if node.matrix is None:
        return np.array(node.rotation or [0.0, 0.0, 0.0, 1.0], dtype=float)
    m = np.array(node.matrix, dtype=float).reshape(4, 4).T[:3, :3]  # column-major in glTF
    m = m / np.linalg.norm(m, axis=0)  # drop the scale
    w = np.sqrt(max(0.0, 1.0 + np.trace(m))) / 2.0
    if w < 1e-6:  # a half turn: take the axis from the largest diagonal element
        k = int(np.argmax(np.diag(m)))
        v = np.zeros(3)
        v[k] = np.sqrt(max(0.0, 1.0 + 2.0 * m[k, k] - np.trace(m))) / 2.0
        j, i = (k + 1) % 3, (k + 2) % 3
        v[j] = (m[j, k] + m[k, j]) / (4.0 * v[k])
        v[i] = (m[i, k] + m[k, i]) / (4.0 * v[k])
        return np.array([*v, 0.0])
    v = np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]) / (4.0 * w)
    return np.array([*v, w])
