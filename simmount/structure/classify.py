"""Mode-type identification from the mode shapes of the structure model.

Each mode is split by kinetic energy into body, frame and axles; the frame's
motion is split into a best-fit rigid motion (mass-weighted least squares)
and an elastic remainder. Then:

* axle modes (axles hold > 50 % of the kinetic energy): named after the axle
  and its dominant rigid-body component (vertical, roll, ...);
* sprung-mass modes (elastic frame energy < 35 %): named after the dominant
  rigid-body component of body + rigid frame about the body CG, a translation
  counting as roll / pitch / yaw when the rotation's instantaneous axis passes
  within `AXIS_REACH` of the body CG (roll about a low roll axis); "body
  dominant" when the body's amplitude in that component is
  `BODY_DOMINANT_RATIO` times the rigid frame's (the body moves on its mounts);
* frame modes (elastic frame energy ≥ 35 %, or the frame holding > 50 % of
  the energy against a body with < 25 %): the elastic rail deflections (total
  rail motion for a frame moving rigidly on its mounts) are split into vertical bending
  (mean of the two rails' z), torsion (half their difference) and lateral
  bending (mean y); the families holding > 25 % of that energy are named,
  the primary first ("Torsion + bending"), a rigid yaw share > 15 % adds
  "Yaw +", the region is "Front"/"Rear" when the energy centroid lies in the
  front/rear 35 % of the rails, and the order of a bending mode is the number
  of zero crossings of its vertical deflection minus one (free–free beam).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize

from .frame import StructureModel

MOTIONS = ("fore-aft", "lateral", "vertical", "roll", "pitch", "yaw")
ORDINALS = {1: "1st", 2: "2nd", 3: "3rd"}


@dataclass(frozen=True)
class ModeType:
    """What a mode is.

    Attributes
    ----------
    kind : {"sprung", "front axle", "rear axle", "frame"}
    motion : str
        Dominant rigid-body component (one of `MOTIONS`) for sprung/axle modes, "" otherwise.
    families : tuple of str
        Frame deformation families, primary first ("torsion", "bending", "lateral bending").
    region : {"front", "rear", ""}
    order : int
        Bending order (1 = two nodal points), 0 when not a bending mode.
    body_dominant : bool
    yaw : bool
        Rigid yaw accompanies a frame mode.
    shares : dict
        Kinetic-energy shares: body, frame, frame_elastic, front_axle, rear_axle.
    """

    kind: str
    motion: str = ""
    families: tuple = ()
    region: str = ""
    order: int = 0
    body_dominant: bool = False
    yaw: bool = False
    shares: dict | None = None

    @property
    def label(self) -> str:
        if self.kind in ("front axle", "rear axle"):
            return f"{self.kind.capitalize()} {self.motion}"
        if self.kind == "sprung":
            return f"Sprung mass {self.motion}" + (" (body dominant)" if self.body_dominant else "")
        fam = list(self.families)
        if fam and fam[0] == "bending" and self.order >= 2:
            fam[0] = f"{ORDINALS.get(self.order, f'{self.order}th')} bending"
        text = " + ".join(fam) if fam else "frame"
        if self.yaw:
            text = "yaw + " + text
        if self.region:
            text = f"{self.region} {text}"
        return text[0].upper() + text[1:]


def _rigid_basis(points: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """Rigid-body motions of frame nodes (6 DOFs each) about ``ref``, shape (6 n_nodes, 6)."""
    n = points.shape[0]
    r = points - ref
    basis = np.zeros((n, 6, 6))
    for j in range(3):
        basis[:, j, j] = 1.0
        basis[:, 3 + j, 3 + j] = 1.0
    # translation of node = θ × r
    basis[:, 0, 4] = r[:, 2]
    basis[:, 0, 5] = -r[:, 1]
    basis[:, 1, 3] = -r[:, 2]
    basis[:, 1, 5] = r[:, 0]
    basis[:, 2, 3] = r[:, 1]
    basis[:, 2, 4] = -r[:, 0]
    return basis.reshape(6 * n, 6)


def _sprung_rigid(mrr: np.ndarray, q_frame: np.ndarray, body_mass_diag: np.ndarray, q_body: np.ndarray) -> np.ndarray:
    """Rigid motion (about the body CG) of body + frame together, mass weighted, shape (6,)."""
    mb = np.diag(body_mass_diag)
    return np.linalg.solve(mrr + mb, mrr @ q_frame + mb @ q_body)


#: A sprung-mass mode is "body dominant" when the body's amplitude in the mode's
#: dominant component is this many times the frame's (the body rocks on its mounts).
BODY_DOMINANT_RATIO = 1.3

#: A translation of the body CG is counted as a rotation (roll, pitch, yaw) when
#: the instantaneous axis of that rotation passes within this distance of the
#: body CG [m]: roll and pitch about axes between ground and roof, yaw about a
#: vertical axis within the wheelbase.
AXIS_REACH = {"roll": 1.2, "pitch": 1.2, "yaw": 2.0}


def _attribute_to_rotations(comp: np.ndarray, q_sprung: np.ndarray) -> np.ndarray:
    """Move translational energy to the rotation whose axis explains it.

    ``comp`` holds the kinetic energy per component (x, y, z, roll, pitch, yaw);
    a sprung-mass roll about a roll axis near the ground carries lateral motion
    at the body CG, which is still a roll mode.
    """
    c = comp.copy()
    qx, qy, _qz, rx, ry, rz = q_sprung
    pairs = (("roll", 1, 3, qy, rx), ("pitch", 0, 4, qx, ry), ("yaw", 1, 5, qy, rz))
    for name, it, ir, qt, qr in pairs:
        if c[it] == 0.0 or abs(qr) < 1e-300:
            continue
        if abs(qt / qr) < AXIS_REACH[name]:
            c[ir] += c[it]
            c[it] = 0.0
    return c


def _sign_changes(y: np.ndarray, frac: float = 0.05) -> int:
    big = y[np.abs(y) > frac * np.max(np.abs(y))]
    return int(np.sum(np.sign(big[1:]) != np.sign(big[:-1])))


def classify_modes(fe: StructureModel, phi: np.ndarray) -> list:
    """`ModeType` of every column of ``phi``.

    Parameters
    ----------
    fe : StructureModel
    phi : ndarray, shape (N, n_modes)
        Mode shapes (any normalisation).

    Returns
    -------
    list of ModeType, length n_modes
    """
    m = fe.m
    mphi = m @ phi
    ke = phi * mphi
    nf = fe.n_frame_dof
    total = ke.sum(axis=0)
    ref = fe.params.body.cg
    rb = _rigid_basis(fe.nodes, ref)
    mff = m[:nf, :nf]
    mrr = rb.T @ (mff @ rb)
    bm = np.diag(fe.m[np.ix_(fe.body_dofs, fe.body_dofs)].toarray())
    x_rail = fe.nodes[fe.rail_left, 0]
    seg = np.gradient(x_rail)  # tributary lengths (sign irrelevant below)
    w = np.abs(seg)

    f = fe.params.frame
    span = f.x_front - f.x_rear
    out = []
    for r in range(phi.shape[1]):
        u = phi[:, r]
        t = total[r]
        s_body = ke[fe.body_dofs, r].sum() / t
        s_fa = ke[fe.front_axle_dofs, r].sum() / t
        s_ra = ke[fe.rear_axle_dofs, r].sum() / t
        uf = u[:nf]
        q = np.linalg.solve(mrr, rb.T @ (mff @ uf))
        el = uf - rb @ q
        ke_frame = ke[:nf, r].sum()
        ke_el = float(el @ (mff @ el))
        s_frame = ke_frame / t
        s_el = ke_el / t
        shares = {"body": s_body, "frame": s_frame, "frame_elastic": s_el, "front_axle": s_fa, "rear_axle": s_ra}
        if s_fa + s_ra > 0.5:
            dofs = fe.front_axle_dofs if s_fa >= s_ra else fe.rear_axle_dofs
            comp = ke[dofs, r]
            out.append(ModeType("front axle" if s_fa >= s_ra else "rear axle", MOTIONS[int(np.argmax(comp))],
                                shares=shares))
            continue
        # rigid components of body (about its CG) and rigid frame (about the body CG)
        ub = u[fe.body_dofs]
        comp = bm * ub**2 + q * (mrr @ q)

        frame_alone = s_frame > 0.5 and s_body < 0.25
        if s_el < 0.35 and not frame_alone:
            comp = _attribute_to_rotations(comp, q_sprung=_sprung_rigid(mrr, q, bm, ub))
            j = int(np.argmax(comp))
            # body dominant: the body moves on its mounts, i.e. its amplitude in the
            # dominant component exceeds the frame's by BODY_DOMINANT_RATIO
            body_dom = bool(abs(ub[j]) > BODY_DOMINANT_RATIO * abs(q[j]))
            out.append(ModeType("sprung", MOTIONS[j], body_dominant=body_dom, shares=shares))
            continue
        # a frame moving rigidly against body and axles is described by its total rail motion
        e6 = (el if s_el >= 0.35 else uf).reshape(-1, 6)
        wl, wr = e6[fe.rail_left, 2], e6[fe.rail_right, 2]
        vl, vr = e6[fe.rail_left, 1], e6[fe.rail_right, 1]
        bend = 0.5 * (wl + wr)
        tors = 0.5 * (wl - wr)
        lat = 0.5 * (vl + vr)
        fam_e = {"bending": w * bend**2, "torsion": w * tors**2, "lateral bending": w * lat**2}
        tot_e = sum(v.sum() for v in fam_e.values())
        fam = sorted(fam_e, key=lambda k: -fam_e[k].sum())
        fams = tuple(k for k in fam if fam_e[k].sum() > 0.25 * tot_e)
        primary = fam_e[fams[0]]
        xc = float(np.sum(x_rail * primary) / primary.sum())
        region = ""
        if xc > f.x_front - 0.35 * span:
            region = "front"
        elif xc < f.x_rear + 0.35 * span:
            region = "rear"
        order = _sign_changes(bend) - 1 if fams[0] == "bending" else 0
        yaw = bool(comp[5] / t > 0.15 or (fams[0] == "torsion" and "lateral bending" in fams))

        out.append(ModeType("frame", "", fams, region, max(order, 0), False, yaw, shares))
    return out


#: Table 1 of the paper: (mode number, name, frequency [Hz]).
TABLE1 = (
    (1, "Sprung mass vertical", 1.72),
    (2, "Sprung mass roll", 2.39),
    (3, "Sprung mass roll (Body dominant)", 3.39),
    (4, "Sprung mass pitch", 5.01),
    (5, "Sprung mass yaw", 8.49),
    (6, "Front axle vertical", 10.18),
    (7, "Rear axle vertical", 10.28),
    (8, "Body fore-aft", 13.97),
    (9, "Rear axle roll", 14.42),
    (10, "Front axle roll", 14.79),
    (11, "Yaw + torsion", 25.34),
    (12, "Torsion + bending", 34.88),
    (13, "Front torsion", 34.88),
    (14, "Front bending", 37.89),
    (15, "Rear bending", 42.38),
    (16, "Rear torsion", 47.67),
    (24, "3rd bending", 194.40),
)


def type_similarity(paper_name: str, t: ModeType) -> float:
    """How well a model mode's type fits a Table 1 name: 1 full, 0.5 partial, 0 none."""
    name = paper_name.lower()
    if name.startswith("sprung mass") or name == "body fore-aft":
        if t.kind != "sprung":
            return 0.0
        motion = "fore-aft" if name == "body fore-aft" else name.split()[2]
        if t.motion != motion:
            return 0.0
        want_body = "body" in name
        if name == "sprung mass roll":
            return 1.0 if not t.body_dominant else 0.5
        if want_body:
            return 1.0 if t.body_dominant else 0.5
        return 1.0
    for axle in ("front axle", "rear axle"):
        if name.startswith(axle):
            return 1.0 if (t.kind == axle and t.motion == name.split()[2]) else 0.0
    if t.kind != "frame":
        return 0.0
    fams = t.families
    if name == "yaw + torsion":
        return 1.0 if ("torsion" in fams and t.yaw) else (0.5 if "torsion" in fams else 0.0)
    if name == "torsion + bending":
        return 1.0 if {"torsion", "bending"} <= set(fams) else (0.5 if fams[0] in ("torsion", "bending") else 0.0)
    if name == "3rd bending":
        return 1.0 if (fams[0] == "bending" and t.order == 3) else (0.5 if "bending" in fams and t.order >= 2 else 0.0)
    region, family = name.split()
    if fams[0] != family:
        return 0.5 if family in fams else 0.0
    return 1.0 if t.region == region else 0.5


def match_table1(freq_hz: np.ndarray, types: list, table=TABLE1, mismatch_cost: float = 2.0) -> list:
    """Assign one model mode to every Table 1 entry (Hungarian, type first, then frequency).

    Cost of pairing is ``|ln(f_model / f_paper)| + mismatch_cost (1 − similarity)``;
    incompatible pairs (similarity 0) cost 100.

    Returns
    -------
    list of (paper_index, model_index, similarity), one per Table 1 row
    """
    nt, nm = len(table), len(types)
    cost = np.full((nt, nm), 100.0)
    sim = np.zeros((nt, nm))
    for i, (_, name, fp) in enumerate(table):
        for j, t in enumerate(types):
            s = type_similarity(name, t)
            sim[i, j] = s
            if s > 0 and freq_hz[j] > 0:
                cost[i, j] = abs(np.log(freq_hz[j] / fp)) + mismatch_cost * (1 - s)
    ri, ci = scipy.optimize.linear_sum_assignment(cost)
    res = [None] * nt
    for i, j in zip(ri, ci):
        res[i] = (i, int(j), float(sim[i, j]) if cost[i, j] < 100 else 0.0)
    return res
