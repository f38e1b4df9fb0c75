#!/usr/bin/python3
"""Writes the fuzz seed corpora (tests/fuzz/corpus/NAME) from real files shipped by Debian
packages (pydicom's test files, CGAL's meshes, mricron's atlas tables) and small generated
files. Run once by hand; the campaigns' minimised corpora are added beside the seeds.
Needs /usr/bin/python3 with python3-pydicom for the DICOM series and RT seeds.
`make_seeds.py rt` writes only the RT Plan / RT Structure Set seeds."""
import gzip, os, struct, sys, tarfile, zlib, io

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")
PYDICOM = "/usr/lib/python3/dist-packages/pydicom/data/test_files"
RT_SAMPLES = "/work/shared/data/rt"  # two real RT Plans from PyMedPhys (its README.md)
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


def rt_dataset(modality, sop_class):
    from pydicom.dataset import Dataset, FileMetaDataset
    from pydicom.uid import ExplicitVRLittleEndian
    ds = Dataset()
    ds.file_meta = FileMetaDataset()
    ds.file_meta.MediaStorageSOPClassUID = sop_class
    ds.file_meta.MediaStorageSOPInstanceUID = "1.2.826.0.1.3680043.9.7777.100"
    ds.file_meta.TransferSyntaxUID = ExplicitVRLittleEndian
    ds.is_little_endian, ds.is_implicit_VR = True, False
    ds.SOPClassUID = sop_class
    ds.SOPInstanceUID = ds.file_meta.MediaStorageSOPInstanceUID
    ds.Modality = modality
    ds.PatientName, ds.PatientID = "Fuzz^Seed", "FUZZ"
    ds.StudyInstanceUID, ds.SeriesInstanceUID = "1.2.826.0.1.3680043.9.7777.1", "1.2.826.0.1.3680043.9.7777.2"
    ds.FrameOfReferenceUID = "1.2.826.0.1.3680043.9.7777.9"
    return ds


def dicom_bytes(ds):
    buf = io.BytesIO()
    ds.save_as(buf, write_like_original=False)
    return buf.getvalue()


def rt_plan(beams, setups=(("1", "HFS"),)):
    """beams: dicts with number, name, type, devices [(type, pairs, boundaries)], control points
    [dict of gantry, collimator, couch, iso, weight, positions {type: [values]}]."""
    from pydicom.dataset import Dataset
    from pydicom.sequence import Sequence
    ds = rt_dataset("RTPLAN", "1.2.840.10008.5.1.4.1.1.481.5")
    ds.RTPlanLabel, ds.RTPlanName, ds.ApprovalStatus = "Seed", "Seed plan", "UNAPPROVED"
    ds.PatientSetupSequence = Sequence()
    for n, position in setups:
        s = Dataset()
        s.PatientSetupNumber, s.PatientPosition = n, position
        ds.PatientSetupSequence.append(s)
    ds.BeamSequence = Sequence()
    for b in beams:
        item = Dataset()
        item.BeamNumber, item.BeamName, item.BeamType = b["number"], b["name"], b.get("type", "STATIC")
        item.RadiationType, item.TreatmentMachineName, item.SourceAxisDistance = "PHOTON", "SeedLinac", "1000"
        item.ReferencedPatientSetupNumber = b.get("setup", 1)
        item.BeamLimitingDeviceSequence = Sequence()
        for t, pairs, bounds in b["devices"]:
            d = Dataset()
            d.RTBeamLimitingDeviceType, d.NumberOfLeafJawPairs = t, pairs
            if bounds:
                d.LeafPositionBoundaries = bounds
            item.BeamLimitingDeviceSequence.append(d)
        item.NumberOfControlPoints = len(b["cps"])
        item.ControlPointSequence = Sequence()
        for k, cp in enumerate(b["cps"]):
            c = Dataset()
            c.ControlPointIndex = k
            for key, attr in (("gantry", "GantryAngle"), ("collimator", "BeamLimitingDeviceAngle"),
                              ("couch", "PatientSupportAngle"), ("iso", "IsocenterPosition"),
                              ("weight", "CumulativeMetersetWeight")):
                if key in cp:
                    setattr(c, attr, cp[key])
            if cp.get("positions"):
                c.BeamLimitingDevicePositionSequence = Sequence()
                for t, values in cp["positions"].items():
                    p = Dataset()
                    p.RTBeamLimitingDeviceType, p.LeafJawPositions = t, values
                    c.BeamLimitingDevicePositionSequence.append(p)
            item.ControlPointSequence.append(c)
        ds.BeamSequence.append(item)
    return dicom_bytes(ds)


def rt_struct(rois):
    """rois: dicts with number, name, type, colour (or None), contours [(geometric type, points)]."""
    from pydicom.dataset import Dataset
    from pydicom.sequence import Sequence
    ds = rt_dataset("RTSTRUCT", "1.2.840.10008.5.1.4.1.1.481.3")
    ds.StructureSetLabel = "Seed"
    f = Dataset()
    f.FrameOfReferenceUID = ds.FrameOfReferenceUID
    ds.ReferencedFrameOfReferenceSequence = Sequence([f])
    ds.StructureSetROISequence, ds.RTROIObservationsSequence, ds.ROIContourSequence = Sequence(), Sequence(), Sequence()
    for r in rois:
        s = Dataset()
        s.ROINumber, s.ROIName, s.ReferencedFrameOfReferenceUID = r["number"], r["name"], ds.FrameOfReferenceUID
        ds.StructureSetROISequence.append(s)
        o = Dataset()
        o.ObservationNumber, o.ReferencedROINumber, o.RTROIInterpretedType = r["number"], r["number"], r["type"]
        ds.RTROIObservationsSequence.append(o)
        c = Dataset()
        c.ReferencedROINumber = r["number"]
        if r.get("colour"):
            c.ROIDisplayColor = r["colour"]
        c.ContourSequence = Sequence()
        for geometric, points in r["contours"]:
            item = Dataset()
            item.ContourGeometricType, item.NumberOfContourPoints = geometric, len(points) // 3
            item.ContourData = ["%g" % v for v in points]
            c.ContourSequence.append(item)
        ds.ROIContourSequence.append(c)
    return dicom_bytes(ds)


def square(cx, cy, z, half):
    return [cx - half, cy - half, z, cx + half, cy - half, z, cx + half, cy + half, z, cx - half, cy + half, z]


def rt_seeds():
    """RT Plan and RT Structure Set seeds: the real files (PyMedPhys' two plans, pydicom's plan,
    truncated plan and structure set), the other RT objects as wrong-type inputs, and generated
    plans and structure sets covering what the real ones lack (MLC + jaws, arcs, several beams and
    set-ups, inherited control point values; several ROIs, holes, points, EXTERNAL)."""
    for name in sorted(os.listdir(RT_SAMPLES)) if os.path.isdir(RT_SAMPLES) else []:
        if name.endswith(".dcm"):
            put("rt_plan", "pymedphys_" + name, open(os.path.join(RT_SAMPLES, name), "rb").read())
    for name in ("rtplan.dcm", "rtplan_truncated.dcm", "rtstruct.dcm", "rtdose_1frame.dcm"):
        data = open(os.path.join(PYDICOM, name), "rb").read()
        put("rt_plan", "pydicom_" + name, data)
        put("rt_struct", "pydicom_" + name, data)
    jaws = [("ASYMX", 1, None), ("ASYMY", 1, None)]
    bounds = [-50 + 10 * k for k in range(11)]
    mlc = [("ASYMX", 1, None), ("ASYMY", 1, None), ("MLCX", 10, bounds)]
    leaves = [-20] * 3 + [-30] * 4 + [-5] * 3 + [20] * 3 + [35] * 4 + [5] * 3
    first = {"gantry": "0", "collimator": "0", "couch": "0", "iso": ["0", "0", "0"], "weight": "0"}
    put("rt_plan", "gen_jaws_4beams.dcm", rt_plan(
        [dict(number=n + 1, name="F%d" % (n + 1), devices=jaws,
              cps=[dict(first, gantry=str(90 * n), couch=str(10 * n), iso=["5", "-10", "20"],
                        positions={"ASYMX": ["-40", "40"], "ASYMY": ["-30", "50"]}), {"weight": "1"}])
         for n in range(4)]))
    put("rt_plan", "gen_mlc.dcm", rt_plan(
        [dict(number=1, name="MLC", devices=mlc,
              cps=[dict(first, collimator="15", positions={"ASYMX": ["-45", "45"], "ASYMY": ["-40", "40"], "MLCX": leaves}),
                   {"weight": "1"}])]))
    put("rt_plan", "gen_arc_mlcy.dcm", rt_plan(
        [dict(number=3, name="Arc", type="DYNAMIC", setup=2,
              devices=[("X", 1, None), ("Y", 1, None), ("MLCY", 10, bounds)],
              cps=[dict(first, gantry="181", positions={"X": ["-30", "30"], "Y": ["-30", "30"], "MLCY": leaves})]
              + [{"gantry": str(181 + 30 * k), "weight": "%.4g" % (k / 6), "positions": {"MLCY": [v + 2 * k for v in leaves]}}
                 for k in range(1, 7)])],
        setups=(("1", "HFS"), ("2", "FFP"))))
    put("rt_plan", "gen_no_setup_hfdr.dcm", rt_plan(
        [dict(number=7, name="Lat", setup=9, devices=jaws,
              cps=[dict(first, gantry="270", positions={"ASYMX": ["-10", "10"], "ASYMY": ["-10", "10"]})])],
        setups=(("1", "HFDR"), ("2", "FFS"))))
    body = [(("CLOSED_PLANAR", square(0, 0, z, 60))) for z in (-8, -4, 0, 4, 8)]
    tumour = [("CLOSED_PLANAR", square(10, -5, z, 12)) for z in (-4, 0, 4)]
    ring = [("CLOSED_PLANAR", square(-20, 20, 0, 15)), ("CLOSED_PLANAR", square(-20, 20, 0, 5))]
    put("rt_struct", "gen_rois.dcm", rt_struct(
        [dict(number=1, name="BODY", type="EXTERNAL", colour=["0", "255", "0"], contours=body),
         dict(number=2, name="PTV", type="PTV", colour=["255", "0", "0"], contours=tumour),
         dict(number=5, name="Ring", type="ORGAN", colour=None, contours=ring),
         dict(number=6, name="Marker", type="MARKER", colour=None, contours=[("POINT", [1, 2, 0])]),
         dict(number=7, name="Line", type="ORGAN", colour=None,
              contours=[("OPEN_PLANAR", [0, 0, 4, 10, 0, 4, 10, 10, 4]), ("CLOSED_PLANAR", [0, 0, 4, 10, 0, 4, 5, 8, 4])])]))
    concave = [0, 0, 0, 30, 0, 0, 30, 30, 0, 20, 30, 0, 20, 10, 0, 10, 10, 0, 10, 30, 0, 0, 30, 0]
    put("rt_struct", "gen_concave_oblique.dcm", rt_struct(
        [dict(number=1, name="U", type="GTV", colour=["10", "20", "30"], contours=[("CLOSED_PLANAR", concave)]),
         dict(number=2, name="Far", type="ORGAN", colour=None,
              contours=[("CLOSED_PLANAR", square(200, -300, 150.5, 40)), ("CLOSED_PLANAR", square(200, -300, 152.5, 20))])]))


if __name__ == "__main__":
    if sys.argv[1:] == ["rt"]:
        rt_seeds()
    else:
        main()
        rt_seeds()
