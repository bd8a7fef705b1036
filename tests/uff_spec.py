"""A second, independent universal-file reader for the tests: every record parsed by the fixed
columns of the format's definition (the I-DEAS / SDRL dataset descriptions, e.g. those pyuff prints
with ``pyuff.datasets.dataset_58.get_structure_58()``), nothing borrowed from simmount or pyuff.

Fortran edit descriptors as columns: ``I10`` an integer right-justified in 10 columns, ``E13.5`` a
real in 13 columns (any digits the columns hold), ``40A2``/``80A1`` a text line of at most 80
characters, ``1X`` a blank. A file is a sequence of datasets, each between two lines holding
``-1`` in columns 1-6, the first line after the opening one the dataset number in columns 1-6.
Any violation raises ``FormatViolation`` naming the dataset, record and line.
"""

from __future__ import annotations

import numpy as np


class FormatViolation(AssertionError):
    pass


def _int(line: str, a: int, b: int, where: str) -> int:
    field = line[a:b]
    try:
        return int(field)
    except ValueError:
        raise FormatViolation(f"{where}: columns {a + 1}-{b} {field!r} are no integer (I{b - a})") from None


def _real(field: str, where: str) -> float:
    try:
        return float(field.replace("D", "E").replace("d", "e"))
    except ValueError:
        raise FormatViolation(f"{where}: {field!r} is no real") from None


def ints(line: str, widths, where: str) -> list:
    out, a = [], 0
    for w in widths:
        out.append(_int(line, a, a + w, where))
        a += w
    return out


def reals(line: str, width: int, n: int, where: str) -> list:
    if len(line.rstrip()) > width * n:
        raise FormatViolation(f"{where}: {len(line.rstrip())} columns, more than {n} fields of {width}")
    return [_real(line[k * width:(k + 1) * width], where) for k in range(n) if line[k * width:(k + 1) * width].strip()]


def text_line(line: str, where: str) -> str:
    if len(line) > 80:
        raise FormatViolation(f"{where}: {len(line)} characters, more than 80 (40A2)")
    if not line.strip():
        raise FormatViolation(f"{where}: an ID line may not be blank ('NONE' in columns 1-4)")
    return line.rstrip()


def datasets(text: str) -> list:
    """(number, lines) of every dataset, delimiters checked."""
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines = lines[:-1]
    out, k = [], 0
    while k < len(lines):
        if lines[k][:6] != "    -1":
            raise FormatViolation(f"line {k + 1}: {lines[k]!r} where a '    -1' delimiter (I6) opens a dataset")
        try:
            end = next(j for j in range(k + 1, len(lines)) if lines[j][:6] == "    -1" and not lines[j][6:].strip())
        except StopIteration:
            raise FormatViolation(f"line {k + 1}: a dataset without its closing delimiter") from None
        num = _int(lines[k + 1], 0, 6, f"line {k + 2}")
        out.append((num, lines[k + 2:end]))
        k = end + 1
    return out


def read_164(body) -> dict:
    w = "dataset 164"
    code = _int(body[0], 0, 10, w + " record 1")
    factors = [_real(v, w + " record 2") for v in body[1].split()]
    return {"units_code": code, "length": factors[0], "force": factors[1], "temp": factors[2]}


def read_2411(body) -> dict:
    ids, xyz = [], []
    for k in range(0, len(body), 2):
        w = f"dataset 2411 node record {k // 2 + 1}"
        ids.append(ints(body[k], (10, 10, 10, 10), w)[0])
        xyz.append(reals(body[k + 1], 25, 3, w + " record 2 (1P3D25.16)"))
    return {"node_nums": np.array(ids), "xyz": np.array(xyz)}


def read_15(body) -> dict:
    ids, xyz = [], []
    for k, line in enumerate(body):  # Format(4I10,1P3E13.5)
        w = f"dataset 15 record {k + 1}"
        ids.append(ints(line, (10, 10, 10, 10), w)[0])
        xyz.append(reals(line[40:], 13, 3, w))
    return {"node_nums": np.array(ids), "xyz": np.array(xyz)}


def read_82(body) -> dict:
    w = "dataset 82"
    num, n, _color = ints(body[0], (10, 10, 10), w + " record 1")
    if n > 250:
        raise FormatViolation(f"{w}: {n} nodes, at most 250")
    text_line(body[1], w + " record 2")
    nodes = []
    for line in body[2:]:
        nodes += ints(line, (10,) * ((len(line) + 9) // 10), w + " record 3 (8I10)")
        if len(line) > 80:
            raise FormatViolation(f"{w}: record 3 longer than 8I10")
    if len(nodes) != n:
        raise FormatViolation(f"{w}: {len(nodes)} nodes where record 1 says {n}")
    return {"trace_num": num, "nodes": nodes}


def read_2414(body) -> dict:
    w = "dataset 2414"
    d = {"label": _int(body[0], 0, 10, w + " record 1"), "name": text_line(body[1], w + " record 2"),
         "location": _int(body[2], 0, 10, w + " record 3"),
         "id": [text_line(body[3 + k], f"{w} record {4 + k}") for k in range(5)]}
    (d["model_type"], d["analysis_type"], d["characteristic"], d["result_type"], d["data_type"],
     d["nvaldc"]) = ints(body[8], (10,) * 6, w + " record 9")
    d["int_data"] = ints(body[9], (10,) * 8, w + " record 10") + ints(body[10], (10, 10), w + " record 11")
    d["real_data"] = reals(body[11], 13, 6, w + " record 12 (6E13.5)") + reals(body[12], 13, 6, w + " record 13")
    ids, vals = [], []
    for k in range(13, len(body), 2):
        ids.append(_int(body[k], 0, 10, w + " record 14"))
        width = 25 if d["data_type"] in (4, 6) else 13
        vals.append(reals(body[k + 1], width, 3 if width == 25 else 6, w + " record 15"))
    d["node_nums"], d["values"] = np.array(ids), np.array(vals)
    return d


def read_55(body) -> dict:
    w = "dataset 55"
    d = {"id": [text_line(body[k], f"{w} record {k + 1}") for k in range(5)]}
    d["model_type"], d["analysis_type"], d["data_ch"], d["spec"], d["data_type"], d["ndv"] = ints(
        body[5], (10,) * 6, w + " record 6")
    n_int, n_real, *rest = ints(body[6], (10,) * 4, w + " record 7")
    d["int_data"] = rest
    d["real_data"] = reals(body[7], 13, 6, w + " record 8 (6E13.5)")[:n_real]
    ids, vals = [], []
    for k in range(8, len(body), 2):
        ids.append(_int(body[k], 0, 10, w + " record 9"))
        vals.append(reals(body[k + 1], 13, 6, w + " record 10 (6E13.5)"))
    d["node_nums"], d["values"] = np.array(ids), np.array(vals)
    return d


def read_58(body) -> dict:
    """ASCII dataset 58; record 12 of the complex double layouts (even: 4E20.12; uneven: E13.5, 2E20.12)."""
    w = "dataset 58"
    d = {"id": [text_line(body[k], f"{w} record {k + 1}") for k in range(5)]}
    r6 = body[5]  # Format(2(I5,I10),2(1X,10A1,I10,I4))
    d["func_type"], d["func_id"], d["version"], d["load_case"] = ints(r6, (5, 10, 5, 10), w + " record 6")
    for side, a in (("rsp", 30), ("ref", 55)):
        if r6[a] != " ":
            raise FormatViolation(f"{w} record 6: column {a + 1} must be blank (1X)")
        d[f"{side}_entity"] = r6[a + 1:a + 11].strip()
        d[f"{side}_node"] = _int(r6, a + 11, a + 21, w + " record 6")
        d[f"{side}_dir"] = _int(r6, a + 21, a + 25, w + " record 6")
    d["ord_data_type"], d["num_pts"], d["spacing"] = ints(body[6], (10, 10, 10), w + " record 7")
    d["abscissa_min"], d["abscissa_inc"], d["z_value"] = reals(body[6][30:], 13, 3, w + " record 7")
    for k, name in enumerate(("abscissa", "numerator", "denominator", "z_axis")):
        line = body[7 + k]  # Format(I10,3I5,2(1X,20A1))
        spec, le, fe, te = ints(line, (10, 5, 5, 5), f"{w} record {8 + k}")
        d[name] = {"spec": spec, "length_exp": le, "force_exp": fe, "temp_exp": te,
                   "label": line[26:46].strip(), "units": line[47:67].strip()}
    data = body[11:]
    if d["ord_data_type"] != 6:
        raise FormatViolation(f"{w}: ordinate data type {d['ord_data_type']}, this reader knows 6 (complex double)")
    if d["spacing"] == 1:
        v = np.array([x for line in data for x in reals(line, 20, 4, w + " record 12 (4E20.12)")])
        d["x"] = d["abscissa_min"] + d["abscissa_inc"] * np.arange(d["num_pts"])
        d["data"] = v[0::2] + 1j * v[1::2]
    else:
        rows = [(reals(line[:13], 13, 1, w + " record 12")[0], *reals(line[13:], 20, 2, w + " record 12"))
                for line in data]
        d["x"] = np.array([r[0] for r in rows])
        d["data"] = np.array([r[1] + 1j * r[2] for r in rows])
    if d["data"].size != d["num_pts"]:
        raise FormatViolation(f"{w}: {d['data'].size} values where record 7 says {d['num_pts']}")
    return d


READERS = {164: read_164, 15: read_15, 2411: read_2411, 82: read_82, 2414: read_2414, 55: read_55, 58: read_58}


def read(path) -> list:
    """(dataset number, parsed dict) of every dataset of a file; unknown datasets are refused."""
    out = []
    for num, body in datasets(open(path, encoding="ascii").read()):
        if num not in READERS:
            raise FormatViolation(f"dataset {num}: not one this reader checks")
        for k, line in enumerate(body):
            if len(line) > 80:
                raise FormatViolation(f"dataset {num} line {k + 1}: {len(line)} columns, more than 80")
        out.append((num, READERS[num](body)))
    return out
