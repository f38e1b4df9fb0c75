#!/usr/bin/python3
"""Writes the fuzz seed corpora (tests/fuzz/corpus/NAME) from real files shipped by Debian
packages (pydicom's test files, CGAL's meshes, mricron's atlas tables) and small generated
files. Run once by hand; the campaigns' minimised corpora are added beside the seeds.
Needs /usr/bin/python3 with python3-pydicom for the DICOM series seeds."""
import gzip, os, struct, sys, tarfile, zlib, io

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")
PYDICOM = "/usr/lib/python3/dist-packages/pydicom/data/test_files"
CGAL = "/usr/share/doc/libcgal-demo/data.tar.gz"
MRICRON = "/usr/share/mricron/templates"
LIMIT = 64 * 1024


def put(harness, name, data):
    d = os.path.join(OUT, harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def nifti(dims, datatype, bitpix, voxels, sform=None, slope=1.0, inter=0.0, magic=b"n+1\0"):
    h = bytearray(352)
    struct.pack_into("<i", h, 0, 348)
    d = [len(dims)] + list(dims) + [1] * (7 - len(dims))
    struct.pack_into("<8h", h, 40, *d)
    struct.pack_into("<hh", h, 70, datatype, bitpix)
    struct.pack_into("<8f", h, 76, 1, 1.5, 2, 2.5, 1, 1, 1, 1)
    struct.pack_into("<fff", h, 108, 352, slope, inter)
    if sform:
        struct.pack_into("<hh", h, 252, 1, 2)
        struct.pack_into("<ffffff", h, 256, 0, 0, 0.3826834, 10, -20, 30)
        struct.pack_into("<12f", h, 280, *sform)
    h[344:348] = magic
    return bytes(h) + voxels


def main():
    # NIfTI: each datatype, plain and gzip, with and without an sform and scaling.
    n = 4 * 3 * 2
    kinds = [(2, 8, "B"), (256, 8, "b"), (4, 16, "h"), (512, 16, "H"), (8, 32, "i"), (768, 32, "I"),
             (16, 32, "f"), (64, 64, "d"), (1024, 64, "q")]
    for dt, bp, fmt in kinds:
        vals = [i * 3 - 10 if fmt in "bhiqfd" else i * 3 for i in range(n)]
        if fmt in "fd":
            vals = [float(v) for v in vals]
        data = struct.pack("<%d%s" % (n, fmt), *vals)
        b = nifti((4, 3, 2), dt, bp, data, sform=[1.5, 0, 0, 5, 0, 2, 0, 6, 0, 0, 2.5, 7] if dt in (4, 16) else None,
                  slope=0.5 if dt == 4 else 1.0)
        put("nifti", "dt%d.nii" % dt, b)
        put("nifti", "dt%d.nii.gz" % dt, gzip.compress(b))
    put("nifti", "2d.nii", nifti((5, 4), 2, 8, bytes(range(20))))
    put("nifti", "nan.nii", nifti((2, 2, 1), 16, 32, struct.pack("<4f", float("nan"), float("inf"), -1.0, 3.4e38)))
    multi = nifti((4, 3, 2), 2, 8, bytes(range(24)))
    put("nifti", "multimember.nii.gz", gzip.compress(multi[:100]) + gzip.compress(multi[100:]) + gzip.compress(b""))
    # MetaImage: raw and compressed, each element type.
    for et, fmt in [("MET_UCHAR", "B"), ("MET_SHORT", "h"), ("MET_USHORT", "H"), ("MET_INT", "i"),
                    ("MET_FLOAT", "f"), ("MET_DOUBLE", "d")]:
        vals = [float(i) if fmt in "fd" else i for i in range(n)]
        data = struct.pack("<%d%s" % (n, fmt), *vals)
        hdr = ("ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
               "TransformMatrix = 1 0 0 0 0.8 0.6 0 -0.6 0.8\nOffset = -10 20.5 3\nElementSpacing = 0.5 0.75 2\n"
               "DimSize = 4 3 2\nElementType = %s\n" % et)
        put("metaimage", "%s.mha" % et, (hdr + "ElementDataFile = LOCAL\n").encode() + data)
        z = zlib.compress(data)
        put("metaimage", "%s_z.mha" % et,
            (hdr + "CompressedData = True\nCompressedDataSize = %d\nElementDataFile = LOCAL\n" % len(z)).encode() + z)
    # Meshes: CGAL's small files; the first byte picks the reader (0 off, 1 obj, 2 stl, 3 ply).
    pick = {"off": 0, "obj": 1, "stl": 2, "ply": 3}
    with tarfile.open(CGAL) as t:
        for m in t.getmembers():
            ext = m.name.rsplit(".", 1)[-1].lower()
            if m.isfile() and ext in pick and m.size <= LIMIT // 3 and "/meshes/" in m.name:
                put("mesh", os.path.basename(m.name), bytes([pick[ext]]) + t.extractfile(m).read())
    cube_v = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
    faces = ["0 2 3 1", "4 5 7 6", "0 1 5 4", "2 6 7 3", "0 4 6 2", "1 3 7 5"]
    put("mesh", "cube_colours.off", b"\0" + ("OFF\n8 6 0\n" + cube_v + "".join("4 %s 255 0 0\n" % f for f in faces)).encode())
    put("mesh", "u.obj", b"\1v 0 0 0\nv 3 0 0\nv 3 3 0\nv 2 3 0\nv 2 1 0\nv 1 1 0\nv 1 3 0\nv 0 3 0\nf 1 2 3 4 5 6 7 8\n")
    stl = b"\0" * 80 + struct.pack("<I", 2)
    for tri in ([0, 0, 0, 1, 0, 0, 0, 1, 0], [1, 0, 0, 1, 1, 0, 0, 1, 0]):
        stl += struct.pack("<12fH", 0, 0, 1, *tri, 0)
    put("mesh", "two.stl", b"\2" + stl)
    ply = (b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
           b"property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
           + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + b"\3" + struct.pack("<3i", 0, 1, 2))
    put("mesh", "tri_le.ply", b"\3" + ply)
    # Classification and label tables.
    put("transfer_function", "points.json", b'{"opacity_unit_distance_mm": 1.0, "points": [{"value": 0, "rgba": [0,0,0,0]}, {"value": 100, "rgba": [1,1,1,0.5]}]}')
    put("transfer_function", "curves.json", b'{"color": [{"value": -1000, "rgb": [0,0,0]}, {"value": 400, "rgb": [1,0.9,0.8]}], "opacity": [{"value": 200, "alpha": 0}, {"value": 1000, "alpha": 0.4}]}')
    put("label_table", "table.json", b'\0{"opacity_unit_distance_mm": 2, "labels": [{"value": 1, "name": "tumour", "rgba": [1,0.2,0.1,0.5]}, {"value": 2, "tf": "ct-bone"}, {"value": 3, "tf": {"points": [{"value": 0, "rgba": [0,0,0,0]}, {"value": 1, "rgba": [1,1,1,1]}]}}, {"value": 4, "visible": false}]}')
    for name in ("aal.nii.txt", "brodmann.nii.txt"):
        p = os.path.join(MRICRON, name)
        if os.path.exists(p):
            put("label_table", name, b"\1" + open(p, "rb").read()[:LIMIT])
    lut = os.path.join(MRICRON, "aal.nii.lut")
    if os.path.exists(lut):
        put("label_table", "aal.lut", b"\2" + open(lut, "rb").read())
    # DICOM files: pydicom's small test files.
    for name in sorted(os.listdir(PYDICOM)):
        p = os.path.join(PYDICOM, name)
        if name.endswith(".dcm") and os.path.getsize(p) <= LIMIT:
            put("dicom_file", name, open(p, "rb").read())
    # DICOM series: three slices of MR_small (positions along the normal, new SOP UIDs), joined.
    try:
        import pydicom
    except ImportError:
        sys.exit("make_seeds: /usr/bin/python3 with python3-pydicom is needed for the series seeds")
    base = pydicom.dcmread(os.path.join(PYDICOM, "MR_small.dcm"))
    for variant, zs in (("regular", [0, 2, 4]), ("variable", [0, 1, 3.5]), ("tilted", [0, 2, 4])):
        parts = []
        for k, z in enumerate(zs):
            ds = base.copy()
            ds.SOPInstanceUID = base.SOPInstanceUID + ".%d" % (k + 1)
            x, y, z0 = [float(v) for v in ds.ImagePositionPatient]
            ds.ImagePositionPatient = [x, y + (0.5 * z if variant == "tilted" else 0), z0 + z]
            buf = io.BytesIO()
            ds.save_as(buf, write_like_original=False)
            parts.append(buf.getvalue())
        put("dicom_series", variant + ".bin", b"\n--\n".join(parts))


if __name__ == "__main__":
    main()
