"""Hostile files and bodies: malformed, truncated, huge or deeply nested meshes and JSON
are refused (InputError / 422 / 413 problem+json) within bounded time; no request may
name a file on the server."""
from __future__ import annotations

import gzip
import json
import struct
import time

import pytest

from solvers.errors import InputError
from tests.service._api_support import assert_problem, study
from tests.service.test_workers import new_job, row

pytestmark = pytest.mark.slow

BOUND_S = 5.0  # generous on a shared 2-core CI machine; each case takes milliseconds


@pytest.fixture(scope="module", autouse=True)
def _mesh_checker_started():
    """The bound is on refusing a file, not on starting the mesh-checking process (app/core/upload_check.py),
    which the app starts when it is created: wait for it once."""
    from app.core import upload_check

    assert upload_check.warm().result(timeout=300)

BARGE = {"name": "barge", "lpp_m": 100.0, "beam_m": 20.0, "draft_m": 5.0, "depth_m": 10.0,
         "hull": {"units": "m", "x_origin": "midship", "z_origin": "keel"}}


def _binary_stl(n_announced: int, n_present: int) -> bytes:
    facet = struct.pack("<12fH", *([0.0] * 3 + [0, 0, 0, 1, 0, 0, 0, 1, 0]), 0)
    return b"\0" * 80 + struct.pack("<I", n_announced) + facet * n_present


HOSTILE_MESHES = {
    "empty.stl": b"",
    "short.stl": b"solid x",
    "announces-a-billion.stl": _binary_stl(1_000_000_000, 2),
    "truncated-binary.stl": _binary_stl(100, 3),
    "nan.stl": b"\0" * 80 + struct.pack("<I", 1) + struct.pack("<12fH", *([float("nan")] * 12), 0),
    "truncated-ascii.stl": b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n",
    "words.stl": b"solid x\nfacet normal 0 0 1\nouter loop\nvertex a b c\nvertex 1 0 0\nvertex 0 1 0\n"
                 b"endloop\nendfacet\nendsolid x\n",
    "random.stl": bytes(range(256)) * 8,
    "garbage.gdf": b"WAMIT\n1 9.81\n0 0\nnot a number\n",
    "garbage.csv": b"x,y,z\n1,2\n,,\nabc,def,ghi\n",
    "not-gzip.stl.gz": b"this is not gzip",
    "truncated.stl.gz": gzip.compress(_binary_stl(10, 10))[:40],
}


@pytest.mark.parametrize("name", sorted(HOSTILE_MESHES))
def test_read_mesh_refuses_hostile_files_quickly(tmp_path, name):
    from solvers.hull.formats import read_mesh

    path = tmp_path / name
    path.write_bytes(HOSTILE_MESHES[name])
    t0 = time.perf_counter()
    with pytest.raises(InputError) as exc:
        read_mesh(path, expected_length_m=100.0)
    assert time.perf_counter() - t0 < BOUND_S
    assert exc.value.field == "hull.mesh" and exc.value.rule


def test_decompression_is_bounded(tmp_path):
    """A gzip bomb is cut at the byte limit while reading, not expanded in full."""
    from solvers.hull.formats._io import read_bounded

    path = tmp_path / "bomb.stl.gz"
    with gzip.open(path, "wb", compresslevel=1) as fh:
        for _ in range(8):
            fh.write(bytes(2**20))
    assert path.stat().st_size < 64 * 1024
    with pytest.raises(InputError, match="after decompression"):
        read_bounded(path, max_bytes=2**20)


@pytest.mark.parametrize("name", sorted(HOSTILE_MESHES))
def test_upload_refuses_hostile_meshes_with_422(service, name):
    t0 = time.perf_counter()
    r = service.client.post("/v1/vessels", data={"definition": json.dumps(BARGE)},
                            files={"mesh": (name, HOSTILE_MESHES[name], "application/octet-stream")},
                            headers=service.h())
    assert time.perf_counter() - t0 < BOUND_S
    assert_problem(r, 422)
    assert str(service.settings.home) not in r.text


def test_upload_over_the_limit_is_413_before_parsing(service):
    big = b"solid x\n" + b" " * (service.settings.max_upload_bytes + 10)
    r = service.client.post("/v1/vessels", data={"definition": json.dumps(BARGE)},
                            files={"mesh": ("big.stl", big, "application/octet-stream")}, headers=service.h())
    assert_problem(r, 413)


DEEP = "[" * 30_000


@pytest.mark.parametrize("path", ["/v1/vessels", "/v1/squat-studies", "/v1/batches", "/v1/seakeeping-campaigns"])
def test_deeply_nested_json_is_a_422_not_a_500(service, path):
    r = service.client.post(path, content=DEEP.encode(), headers=service.h(**{"content-type": "application/json"}))
    assert_problem(r, 422)


def test_deeply_nested_definition_part_is_a_422(service):
    r = service.client.post("/v1/vessels", data={"definition": DEEP},
                            files={"mesh": ("b.stl", b"solid x", "application/octet-stream")}, headers=service.h())
    assert_problem(r, 422, "definition")


def test_nested_within_parser_depth_is_refused_by_the_definition_depth_limit(service):
    from app.core.vessels import MAX_DEFINITION_DEPTH

    d = dict(BARGE, hull={"parametric": "container", "x": json.loads("[" * 200 + "]" * 200)})
    r = service.client.post("/v1/vessels", json=d, headers=service.h())
    body = assert_problem(r, 422)
    assert str(MAX_DEFINITION_DEPTH) in body["detail"]


def test_huge_json_body_is_413(service):
    r = service.client.post("/v1/squat-studies", json=study(offsets_m=[0.0] * 20_000), headers=service.h())
    assert_problem(r, 413)


SERVER_PATHS = ["/etc/passwd", "../../../etc/passwd", "..\\..\\windows\\win.ini", "dtc/DTC-scaled.stl.gz",
                "file:///etc/passwd", "~/.fairway/fairway.db", "meshes/../fairway.db"]


@pytest.mark.parametrize("value", SERVER_PATHS)
@pytest.mark.parametrize("where", ["hull.mesh", "hull.path", "hull.file", "path", "mesh", "hull.mesh_file",
                                   "published.filename", "hull.bulb.dir"])
def test_a_definition_may_not_name_a_server_file(service, where, value):
    d = json.loads(json.dumps(BARGE))
    d["hull"] = {"parametric": "container", **d["hull"]}
    target = d
    *parents, last = where.split(".")
    for key in parents:
        target = target.setdefault(key, {})
    target[last] = value
    r = service.client.post("/v1/vessels", json=d, headers=service.h())
    assert_problem(r, 422, where)
    assert "root:" not in r.text  # nothing was read
    # and not through multipart either
    r = service.client.post("/v1/vessels", data={"definition": json.dumps(d)},
                            files={"mesh": ("b.stl", _binary_stl(1, 1), "application/octet-stream")},
                            headers=service.h())
    assert_problem(r, 422, where)


@pytest.mark.parametrize("filename", ["../../evil.stl", "/etc/cron.d/x.stl", "a/../../b.stl.gz"])
def test_uploaded_file_name_never_becomes_a_path(service, filename, tmp_path):
    from solvers.hull.analytic import box_barge
    from solvers.hull.formats import write_mesh

    data = write_mesh(box_barge(100.0, 20.0, 10.0, 10, 4, 4), tmp_path / "barge.stl").read_bytes()
    if filename.endswith(".gz"):
        data = gzip.compress(data)
    r = service.client.post("/v1/vessels", data={"definition": json.dumps(BARGE)},
                            files={"mesh": (filename, data, "application/octet-stream")}, headers=service.h())
    assert r.status_code == 201, r.text
    stored = r.json()["definition"]["hull"]["mesh"]
    assert set(stored) == {"sha256", "ext"} and "/" not in stored["ext"]
    files = [p for p in service.settings.home.rglob("*") if p.is_file()]
    assert all(service.settings.home in p.parents for p in files)
    assert not (service.settings.home.parent / "evil.stl").exists()


# --- ASCII STL memory bombs (issue 18, item 9) ----------------------------------------------

def _facets_ascii(n: int) -> bytes:
    facet = (b" facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
             b"  endloop\n endfacet\n")
    return facet * n


STL_BOMBS = {
    # 2.2 kB gzip: one 200 kB token among a million one-character ones (numpy asked for 195 GiB)
    "long-token.stl.gz": gzip.compress(b"solid x\nfacet normal 0 0 1\nouter loop\nvertex " + b"1" * 200_000
                                       + b" " + b"a " * 1_000_000 + b"\nendsolid x\n", 9),
    # 31 kB gzip, 32 MB of one-character tokens (took the API from 485 to 776 MB)
    "one-char-tokens.stl.gz": gzip.compress(b"solid x\nfacet normal 0 0 1\nouter loop\n" + b"a " * 16_000_000
                                            + b"\nendsolid x\n", 9),
    # valid facets, then junk facets one-character tokens long, every facet well under a chunk
    "junk-between-facets.stl.gz": gzip.compress(b"solid x\n" + _facets_ascii(10)
                                                + (b"a " * 100_000 + b"endfacet\n") * 80 + b"endsolid x\n", 9),
}


def _peak_parse_bytes(data: bytes, **kw) -> tuple[int, Exception | None]:
    """Peak memory (bytes, tracemalloc: Python objects and numpy buffers) that parsing ``data`` allocates."""
    import tracemalloc

    from solvers.hull.formats import parse_stl

    tracemalloc.start()
    tracemalloc.reset_peak()
    err = None
    try:
        parse_stl(data, name="bomb.stl", **kw)
    except Exception as exc:  # returned to the test, which says what it expects
        err = exc
    finally:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    return peak, err


#: What the ASCII STL reader may allocate beyond the file's own bytes on a refused file.
STL_REFUSAL_PEAK_BYTES = 16 * 2**20


@pytest.mark.parametrize("name", sorted(STL_BOMBS))
def test_ascii_stl_bombs_are_refused_in_bounded_memory_and_time(name):
    data = gzip.decompress(STL_BOMBS[name])
    t0 = time.perf_counter()
    peak, err = _peak_parse_bytes(data)
    elapsed = time.perf_counter() - t0
    assert isinstance(err, InputError), repr(err)
    assert err.field == "hull.mesh" and err.rule
    assert peak < STL_REFUSAL_PEAK_BYTES, \
        f"{peak / 2**20:.0f} MiB allocated to refuse a {len(data) / 2**20:.0f} MiB file"
    assert elapsed < BOUND_S


@pytest.mark.parametrize("name", sorted(STL_BOMBS))
def test_ascii_stl_bombs_are_422_uploads(service, name):
    r = service.client.post("/v1/vessels", data={"definition": json.dumps(BARGE)},
                            files={"mesh": (name, STL_BOMBS[name], "application/octet-stream")}, headers=service.h())
    assert_problem(r, 422, "hull.mesh")


def test_ascii_stl_facet_limit_applies_while_reading():
    """Over the facet limit the reader stops: the junk after the limit is never tokenised."""
    data = b"solid x\n" + _facets_ascii(3000) + b"a " * 4_000_000 + b"\nendsolid x\n"
    peak, err = _peak_parse_bytes(data, max_facets=1000)
    assert isinstance(err, InputError) and "limit" in err.rule, repr(err)
    assert peak < STL_REFUSAL_PEAK_BYTES


def test_ascii_stl_reports_where_the_grammar_breaks():
    from solvers.hull.formats import parse_stl

    quad = _facets_ascii(5).replace(b"   vertex 0 1 0\n  endloop", b"   vertex 0 1 0\n   vertex 1 1 0\n  endloop", 1)
    with pytest.raises(InputError, match=r"facet 1: expected 'endloop', found 'vertex'"):
        parse_stl(b"solid x\n" + quad + b"endsolid x\n")
    words = _facets_ascii(5).replace(b"vertex 1 0 0", b"vertex 1 zero 0")
    with pytest.raises(InputError, match="non-numeric"):
        parse_stl(b"solid x\n" + words + b"endsolid x\n")


def test_ascii_stl_reader_keeps_multi_solid_files_and_matches_the_binary_reader(tmp_path):
    from solvers.hull.analytic import box_barge
    from solvers.hull.formats import parse_stl, write_mesh
    from solvers.hull.formats.stl import write_stl

    barge = box_barge(100.0, 20.0, 10.0, 10, 4, 4)
    text = write_stl(barge, tmp_path / "a.stl", binary=False).read_bytes()
    binary = write_mesh(barge, tmp_path / "b.stl").read_bytes()
    a, b = parse_stl(text), parse_stl(binary)
    assert a.n_panels == b.n_panels > 0
    assert abs(a.vertices - b.vertices).max() < 1e-4  # binary is float32
    two = text + text.replace(b"solid ", b"solid second ")
    assert parse_stl(two).n_panels == 2 * a.n_panels


# --- canal sections and dimensions, failures without crash text (issue 18, item 15) -------------

BOW_TIE = [[-200, 0], [200, -25], [-200, -25], [200, 0]]
HUGE_SECTION = [[-1e300, 0], [0, -1e300], [1e300, 0]]


@pytest.fixture
def real_solver(monkeypatch):
    """The real catalogue and the squat solver's input checks (the shared fixture turns them off)."""
    from app.core import vessels
    from tests.service import _api_support

    monkeypatch.setattr(vessels, "catalogue_names", _api_support.REAL_CATALOGUE_NAMES)
    monkeypatch.setattr(vessels, "squat_solver_checks", _api_support.REAL_SOLVER_CHECKS)


@pytest.mark.parametrize("spec, field", [
    ({"points_y_z_m": BOW_TIE}, "canal.points_y_z_m"),
    ({"points_y_z_m": [[-100, 0], [50, -20], [-50, -20], [100, 0]]}, "canal.points_y_z_m"),
    ({"points_y_z_m": [[-100, 0], [0, -20], [100, -20], [-50, -10], [60, 0]]}, "canal.points_y_z_m"),
    ({"points_y_z_m": HUGE_SECTION}, "canal.points_y_z_m"),
    ({"points_y_z_m": [[-1e6, 0], [0, -20], [1e6, 0]]}, "canal.points_y_z_m"),
    ({"points_y_z_m": [[-100, 0], [0, -2e4], [100, 0]]}, "canal.points_y_z_m"),
    ({"width_m": 1e308, "depth_m": 19.65}, "canal.width_m"),
    ({"width_m": 600, "depth_m": 1e5}, "canal.depth_m"),
])
def test_canals_that_cross_themselves_or_exceed_physical_bounds_are_refused(spec, field):
    from solvers.squat.canal import make_canal

    with pytest.raises(InputError) as exc:
        make_canal(spec)
    assert exc.value.field == field and exc.value.rule


def test_sections_that_touch_but_do_not_cross_are_kept():
    from solvers.squat.canal import make_canal

    trench = make_canal({"points_y_z_m": [[-160, 0], [-110, -19.65], [-20, -19.65], [-15, -25], [15, -25],
                                          [20, -19.65], [110, -19.65], [160, 0]]})
    assert trench.area_m2 > 0
    island = make_canal({"points_y_z_m": [[-100, 0], [-50, -20], [0, 0], [50, -20], [100, 0]]})
    assert island.area_m2 == pytest.approx(2000.0)


@pytest.mark.parametrize("over, field", [
    ({"canal": {"points_y_z_m": BOW_TIE}}, "canal.points_y_z_m"),
    ({"canal": {"points_y_z_m": HUGE_SECTION}}, "canal.points_y_z_m"),
    ({"canal": {"width_m": 1e308, "depth_m": 19.65}}, "canal.width_m"),
    ({"canal": {"width_m": 600, "depth_m": 1e300}}, "canal.depth_m"),
    ({"canal": {"width_m": "inf", "depth_m": 19.65}, "offsets_m": [1e300]}, "offsets_m.0"),
    ({"gm_m": 1e308}, "gm_m"),
    ({"required_ukc_m": 1e308}, "required_ukc_m"),
    # the fields added with the free-surface method and the speeds (issue 18 item 3)
    ({"canal": {"width_m": "inf", "depth_m": "inf"}, "speeds_m_s": [1e308]}, "speeds_m_s.0"),
    ({"speeds_m_s": [2.0, 51.0]}, "speeds_m_s.1"),
    ({"speeds_m_s": [2.0] * 10**4}, "speeds_m_s"),
    ({"method": "x" * 20_000}, "method"),
    ({"method": "free_surface", "free_surface": {"cells_per_lpp": 10**4000 - 1}}, "free_surface.cells_per_lpp"),
    ({"method": "free_surface", "free_surface": {"truncation_lpp": 1e308}}, "free_surface.truncation_lpp"),
])
def test_hostile_canals_and_dimensions_are_422_not_500(service, real_solver, over, field):
    r = service.client.post("/v1/squat-studies", json=study(**over), headers=service.h())
    body = assert_problem(r, 422)
    assert any(e["field"].startswith(field) for e in body["errors"]), body  # the field, or one of its items
    assert "Error" not in body["detail"] and "Traceback" not in r.text


def test_physical_bounds_are_in_the_openapi_schema(service):
    spec = service.client.get("/openapi.json").json()
    text = json.dumps(spec["components"]["schemas"]["Canal"])
    from solvers.squat.canal import MAX_CANAL_DEPTH_M, MAX_CANAL_WIDTH_M

    assert str(int(MAX_CANAL_WIDTH_M)) in text and str(int(MAX_CANAL_DEPTH_M)) in text


SQUAT_REQUEST = {"vessel": "mega-jumbo", "vessel_ref": {"catalogue": "mega-jumbo"},
                 "canal": {"width_m": 600.0, "depth_m": 19.65, "points_y_z_m": None},
                 "offsets_m": [0.0, 50.0], "gm_m": 5.0, "required_ukc_m": 1.0, "mesh": "coarse"}


def test_a_study_with_a_non_finite_result_fails_with_a_stated_reason(db, settings, monkeypatch):
    """The solver is replaced by one answering NaN sinkage at the second offset (what a
    1e300 m section gave): the job fails saying which quantity at which offset, not succeeded."""
    import solvers.squat
    from workers import squat
    from workers.runner import run_job

    def nan_study(vessel, canal, offsets_m, progress=None, **kw):
        good = {"offset_m": 0.0, "sinkage_m": 0.5, "trim_rad": 1e-3, "heel_rad": 0.0, "F3_N": -1e6}
        return {"n_panels": 600, "results": [good, {**good, "offset_m": 50.0, "sinkage_m": None}]}

    monkeypatch.setattr(solvers.squat, "run_squat_study", nan_study)
    job_id = new_job(db, request=SQUAT_REQUEST)
    assert run_job(job_id, squat.run, settings=settings) == "failed"
    error = row(db, job_id).error
    assert "non-finite" in error and "sinkage_m" in error and "offsets_m.1" in error, error


def test_a_non_finite_speed_row_fails_the_study_too(db, settings, monkeypatch):
    """A null in one of an offset's at_speeds rows (speeds_m_s) fails the job naming offset and speed."""
    import solvers.squat
    from workers import squat
    from workers.runner import run_job

    def nan_speed(vessel, canal, offsets_m, progress=None, **kw):
        good = {"offset_m": 0.0, "sinkage_m": 0.5, "trim_rad": 1e-3, "heel_rad": 0.0, "F3_N": -1e6}
        return {"n_panels": 600, "results": [{**good, "at_speeds": [good, {**good, "sinkage_max_m": None}]},
                                             {**good, "offset_m": 50.0}]}

    monkeypatch.setattr(solvers.squat, "run_squat_study", nan_speed)
    job_id = new_job(db, request={**SQUAT_REQUEST, "speeds_m_s": [2.0, 4.0]})
    assert run_job(job_id, squat.run, settings=settings) == "failed"
    error = row(db, job_id).error
    assert "non-finite sinkage_max_m at offsets_m.0 and speeds_m_s.1" in error, error


def test_an_unexpected_solver_exception_leaves_its_text_in_the_log_not_the_job(db, settings, monkeypatch, caplog):
    import solvers.squat
    from workers import squat
    from workers.runner import run_job

    crash = "CPUDispatcher(<function _assemble at 0x7f>) returned a result with an exception set"

    def crashing_study(*args, **kw):
        raise SystemError(crash)

    monkeypatch.setattr(solvers.squat, "run_squat_study", crashing_study)
    job_id = new_job(db, request=SQUAT_REQUEST)
    assert run_job(job_id, squat.run, settings=settings) == "failed"
    error = row(db, job_id).error
    assert "CPUDispatcher" not in error and "SystemError" not in error and "0x7f" not in error, error
    assert error.startswith("internal error") and job_id in error
    assert crash in caplog.text  # the log keeps it


# --- meshes by reference belong to their organisation; no server paths (issue 18, item 10) ------

def _barge_stl(tmp_path) -> bytes:
    from solvers.hull.analytic import box_barge
    from solvers.hull.formats import write_mesh

    return write_mesh(box_barge(100.0, 20.0, 10.0, 10, 4, 4), tmp_path / "barge.stl").read_bytes()


def _upload(service, data: bytes, org="alpha", filename="barge.stl", definition=BARGE):
    return service.client.post("/v1/vessels", data={"definition": json.dumps(definition)},
                               files={"mesh": (filename, data, "application/octet-stream")}, headers=service.h(org))


def _by_reference(service, ref: dict, org: str):
    d = json.loads(json.dumps(BARGE))
    d["hull"]["mesh"] = ref
    return service.client.post("/v1/vessels", json=d, headers=service.h(org))


def test_a_mesh_reference_to_another_organisations_upload_is_a_422_revealing_nothing(service, tmp_path):
    r = _upload(service, _barge_stl(tmp_path), org="alpha")
    assert r.status_code == 201, r.text
    ref = r.json()["definition"]["hull"]["mesh"]
    theirs = _by_reference(service, ref, "beta")
    body = assert_problem(theirs, 422, "hull.mesh")
    unknown = assert_problem(_by_reference(service, {"sha256": "0" * 64, "ext": ref["ext"]}, "beta"), 422, "hull.mesh")
    assert body["detail"] == unknown["detail"]  # the same answer whether the mesh exists elsewhere or not
    assert ref["sha256"] not in theirs.text.replace(json.dumps(ref), "")
    # the uploader may reuse its own mesh by reference
    mine = _by_reference(service, ref, "alpha")
    assert mine.status_code == 201, mine.text
    assert mine.json()["mesh_sha256"] == ref["sha256"]


@pytest.mark.parametrize("ref", [{"sha256": "f" * 64, "ext": ".stl"}, {"sha256": "f" * 64, "ext": ".stl.gz"},
                                 {"sha256": "../../etc", "ext": ".stl"}, {"sha256": "a" * 64, "ext": "/passwd"}])
def test_a_missing_or_malformed_mesh_reference_names_no_server_path(service, ref):
    r = _by_reference(service, ref, "alpha")
    assert_problem(r, 422, "hull.mesh")
    assert str(service.settings.home) not in r.text and "meshes/" not in r.text, r.text


def test_a_stored_mesh_gone_from_disk_names_no_server_path(service, tmp_path):
    r = _upload(service, _barge_stl(tmp_path))
    ref = r.json()["definition"]["hull"]["mesh"]
    for p in (service.settings.meshes_dir / ref["sha256"]).iterdir():
        p.unlink()
    r = _by_reference(service, ref, "alpha")
    assert_problem(r, 422, "hull.mesh")
    assert str(service.settings.home) not in r.text and "meshes/" not in r.text, r.text


def test_successful_uploads_name_no_server_path(service, tmp_path):
    r = _upload(service, _barge_stl(tmp_path))
    assert r.status_code == 201
    assert str(service.settings.home) not in r.text and "meshes/" not in r.text


def test_a_catalogue_vessel_without_hull_data_names_no_server_path(service, monkeypatch, tmp_path):
    from app.core import vessels

    monkeypatch.setenv("FAIRWAY_HULL_DATA", str(tmp_path / "nowhere"))
    vessels._catalogue_entry.cache_clear()
    vessels._catalogue_vessel.cache_clear()
    try:
        r = service.client.get("/v1/catalogue/vessels/dtc", headers=service.h())
    finally:
        vessels._catalogue_entry.cache_clear()
        vessels._catalogue_vessel.cache_clear()
    body = assert_problem(r, 503)
    assert str(tmp_path) not in r.text and "looked in" not in body["detail"], body
    assert "FAIRWAY_HULL_DATA" in body["detail"]


# --- refused uploads leave nothing on disk (issue 18, item 11) ---------------------------------

def _stored_files(service) -> list:
    d = service.settings.meshes_dir
    return sorted(p for p in d.rglob("*") if p.is_file()) if d.exists() else []


@pytest.mark.parametrize("name", sorted(set(HOSTILE_MESHES) - {"empty.stl"}) + sorted(STL_BOMBS))
def test_a_refused_upload_leaves_nothing_under_meshes(service, name):
    data = {**HOSTILE_MESHES, **STL_BOMBS}[name]
    assert_problem(_upload(service, data, filename=name), 422)
    assert _stored_files(service) == []


def test_a_good_mesh_with_a_refused_definition_leaves_nothing_and_a_good_one_stores_one_file(service, tmp_path):
    stl = _barge_stl(tmp_path)
    wrong_scale = dict(BARGE, hull={**BARGE["hull"], "units": "mm"})  # a 0.1 m barge for Lpp 100 m
    assert_problem(_upload(service, stl, definition=wrong_scale), 422)
    assert _stored_files(service) == []
    r = _upload(service, stl)
    assert r.status_code == 201, r.text
    sha = r.json()["mesh_sha256"]
    assert _stored_files(service) == [service.settings.meshes_dir / sha / "mesh.stl"]
    # the same file refused with another definition keeps the stored one (another vessel uses it)
    assert_problem(_upload(service, stl, definition=wrong_scale), 422)
    assert _stored_files(service) == [service.settings.meshes_dir / sha / "mesh.stl"]


# --- bounded strings and numbers (issue 18, item 17) --------------------------------------------

def _campaign(**over) -> dict:
    from tests.service.test_campaign_api import campaign

    return campaign(**over)


@pytest.mark.parametrize("over, field", [
    ({"name": "x" * 50_000}, "name"),
    ({"description": "x" * 50_000}, "description"),
    ({"seed": 10**4000 - 1}, "seed"),
    ({"seed": 2**64}, "seed"),
    ({"tables": [{"name": "t" * 10_000, "loadings_kg_m": [2.24], "sea_states": [{"hs_m": 0.5, "tz_s": 2.5}]}],
      "loadings_kg_m": None, "sea_states": None}, "tables.0.name"),
], ids=["long-name", "long-description", "4000-digit-seed", "seed-2^64", "long-table-name"])
def test_campaign_strings_and_numbers_are_bounded(service, hull_data_dir, over, field):
    body = {k: v for k, v in _campaign(**over).items() if v is not None}
    r = service.client.post("/v1/seakeeping-campaigns", json=body, headers=service.h(), timeout=30)
    assert_problem(r, 422, field)
    assert len(r.content) < 10_000  # the answer does not echo the huge value


def test_campaign_library_bounds_name_and_seed():
    from solvers.seakeeping.campaign import MAX_NAME_CHARS, MAX_SEED, load_campaign

    ok = _campaign(name="n" * MAX_NAME_CHARS, seed=MAX_SEED)
    assert load_campaign(ok).seed == MAX_SEED
    for over, field in (({"name": "n" * (MAX_NAME_CHARS + 1)}, "name"), ({"seed": MAX_SEED + 1}, "seed")):
        with pytest.raises(InputError) as exc:
            load_campaign(_campaign(**over))
        assert exc.value.field == field


@pytest.mark.parametrize("where, value", [
    ("hull.family_note", "x" * 50_000),
    ("name", "x" * 50_000),
    ("lpp_m", 10**4000 - 1),
    ("hull.bulb.length_m", 10**400),
], ids=["long-key-value", "long-name", "4000-digit-lpp", "400-digit-bulb"])
def test_vessel_definition_strings_and_numbers_are_bounded(service, where, value):
    d = {"name": "ship", "lpp_m": 364.9, "beam_m": 57.0, "draft_m": 17.0, "depth_m": 30.0, "gm_m": 5.0,
         "hull": {"parametric": "container", "block_coefficient": 0.687, "waterplane_coefficient": 0.8126,
                  "midship_coefficient": 0.984, "lcb_m": -5.65, "lcf_m": -16.44, "if_m4": 1.38e8,
                  "bulb": {"length_m": 9.1, "area_ratio": 0.08, "height_ratio": 0.7}}}
    target = d
    *parents, last = where.split(".")
    for key in parents:
        target = target[key]
    target[last] = value
    r = service.client.post("/v1/vessels", json=d, headers=service.h())
    body = assert_problem(r, 422, where)
    assert len(r.content) < 10_000, body["detail"][:200]


def test_json_with_a_number_of_5000_digits_is_a_422(service):
    body = json.dumps(_campaign()).replace('"seed": 7', '"seed": ' + "9" * 5000)
    r = service.client.post("/v1/seakeeping-campaigns", content=body.encode(),
                            headers=service.h(**{"content-type": "application/json"}))
    assert_problem(r, 422)
    assert len(r.content) < 10_000


@pytest.mark.parametrize("value", [10**400, -(10**4000 - 1), True, False])
def test_library_number_checks_refuse_huge_integers_and_booleans(value):
    from solvers.errors import require_finite, require_positive_finite

    for check in (require_finite, require_positive_finite):
        with pytest.raises(InputError) as exc:
            check("lpp_m", value)
        assert exc.value.field == "lpp_m" and len(exc.value.rule) < 200


# --- error answers that help (issue 18, item 5) -------------------------------------------------

JSON_ROUTES = ["/v1/squat-studies", "/v1/vessels", "/v1/seakeeping-campaigns", "/v1/batches"]


@pytest.mark.parametrize("path", JSON_ROUTES)
def test_malformed_json_names_body_with_line_and_column(service, path):
    text = '{\n  "vessel": "mega-jumbo",\n  "canal": {"width_m": 600,, "depth_m": 19.65}\n}'
    r = service.client.post(path, content=text.encode(), headers=service.h(**{"content-type": "application/json"}))
    body = assert_problem(r, 422, "body")
    [err] = body["errors"]
    assert "line 3, column 28" in err["rule"], err  # the second comma


@pytest.mark.parametrize("path", ["/v1/squat-studies", "/v1/seakeeping-campaigns", "/v1/batches"])
@pytest.mark.parametrize("ctype", [None, "text/plain"])
def test_a_body_without_the_json_content_type_gets_a_hint(service, path, ctype):
    headers = service.h() if ctype is None else service.h(**{"content-type": ctype})
    r = service.client.post(path, content=json.dumps(study()).encode(), headers=headers)
    body = assert_problem(r, 422, "body")
    assert "Content-Type: application/json" in body["detail"], body


@pytest.mark.parametrize("canal", [{"width_m": True, "depth_m": 19.65}, {"width_m": 600, "depth_m": True},
                                   {"width_m": 600, "depth_m": False}])
def test_booleans_are_not_numbers(service, canal):
    r = service.client.post("/v1/squat-studies", json=study(canal=canal), headers=service.h())
    body = assert_problem(r, 422)
    assert any(e["field"] in ("canal.width_m", "canal.depth_m") for e in body["errors"]), body


@pytest.mark.parametrize("over, field", [({"gm_m": True}, "gm_m"), ({"offsets_m": [True]}, "offsets_m.0"),
                                         ({"required_ukc_m": False}, "required_ukc_m"),
                                         ({"speeds_m_s": [2.0, True]}, "speeds_m_s.1"),
                                         ({"method": "free_surface", "free_surface": {"cells_per_beam": True}},
                                          "free_surface.cells_per_beam")])
def test_booleans_are_not_numbers_anywhere_in_a_study(service, over, field):
    assert_problem(service.client.post("/v1/squat-studies", json=study(**over), headers=service.h()), 422, field)


def test_a_vessel_definition_refuses_booleans_as_numbers(service):
    d = json.loads(json.dumps(BARGE))
    d["hull"] = {"parametric": "container", "block_coefficient": 0.687, "waterplane_coefficient": 0.8126,
                 "midship_coefficient": 0.984, "lcb_m": -5.65, "lcf_m": -16.44, "if_m4": 1.38e8}
    d.update(lpp_m=364.9, beam_m=57.0, draft_m=17.0, depth_m=True, gm_m=5.0)
    assert_problem(service.client.post("/v1/vessels", json=d, headers=service.h()), 422, "depth_m")


# --- per-process mesh cache capped by size (issue 18, item 12) ----------------------------------

def _cached_bytes(cache) -> int:
    import numpy as np

    return sum(v.nbytes for mesh, _ in cache.values() for v in vars(mesh).values() if isinstance(v, np.ndarray))


def test_the_mesh_cache_is_capped_by_size(tmp_path, monkeypatch):
    from solvers.hull import vessel
    from solvers.hull.analytic import box_barge
    from solvers.hull.formats import write_mesh

    monkeypatch.setattr(vessel, "_MESH_CACHE", {})
    paths = [write_mesh(box_barge(100.0, 20.0, 10.0, 10 * k, 4, 4), tmp_path / f"b{k}.stl") for k in (1, 2, 3, 4)]
    vessel._cached_read(paths[0], "m", 1.0, 100.0)
    one = _cached_bytes(vessel._MESH_CACHE)
    vessel._MESH_CACHE.clear()
    cap = int(4.5 * one)  # holds b1 + b2 (3 units) or b4 alone, not b1 to b4 (10 units)
    monkeypatch.setattr(vessel, "MESH_CACHE_MAX_BYTES", cap, raising=False)
    for p in paths:
        mesh, _ = vessel._cached_read(p, "m", 1.0, 100.0)
        assert mesh.n_panels > 0
        assert _cached_bytes(vessel._MESH_CACHE) <= cap
    assert len(vessel._MESH_CACHE) >= 1  # the newest is kept
    monkeypatch.setattr(vessel, "MESH_CACHE_MAX_BYTES", one // 2, raising=False)
    vessel._MESH_CACHE.clear()
    vessel._cached_read(paths[3], "m", 1.0, 100.0)
    assert vessel._MESH_CACHE == {}  # a mesh larger than the cap is not cached at all


def test_an_upload_is_checked_outside_the_api_process(service, tmp_path):
    """The mesh is read, cleaned and measured in the checking process: the API process's own mesh
    cache never sees it (a 1M-facet upload left 950 MB in the API process)."""
    from solvers.hull import vessel

    vessel._MESH_CACHE.clear()
    r = _upload(service, _barge_stl(tmp_path))
    assert r.status_code == 201, r.text
    assert r.json()["hydrostatics"]["displacement_m3"] == pytest.approx(100.0 * 20.0 * 5.0, rel=1e-6)
    assert vessel._MESH_CACHE == {}


@pytest.mark.parametrize("limit", ["memory", "time"])
def test_an_upload_over_the_checking_limits_is_a_422_and_the_next_one_works(service, tmp_path, monkeypatch, limit):
    from app.core import upload_check

    stl = _barge_stl(tmp_path)
    upload_check.reset()
    if limit == "memory":
        monkeypatch.setattr(upload_check, "MEMORY_BYTES", 64 * 2**20)  # not even numpy fits
    else:
        monkeypatch.setattr(upload_check, "TIME_S", 1e-4)
    body = assert_problem(_upload(service, stl), 422, "mesh")
    assert ("memory" if limit == "memory" else "longer than") in body["detail"], body
    assert _stored_files(service) == []
    monkeypatch.undo()
    upload_check.reset()
    assert upload_check.warm().result(timeout=300)
    r = _upload(service, stl)
    assert r.status_code == 201, r.text
