"""Streaming dump reader: plain and gzipped, batched parsing, and failures that name file and frame."""

import gzip

import numpy as np
import pytest

from scene.dump import DumpError, dump_files, dump_step, iter_frames, iter_run_frames, read_frames
from analysis.dem.synthetic import format_frame, write_dump

BOX = np.array([[0.0, 4.0], [-1.0, 9.0], [0.0, 3.0]])


def atoms(n, seed):
    rng = np.random.default_rng(seed)
    return {"type": rng.integers(1, 4, n), "radius": rng.choice([0.5, 0.75, 1.0], n),
            "x": rng.random(n) * 4, "y": rng.random(n) * 8, "z": rng.random(n) * 3,
            "vx": rng.normal(size=n), "vy": rng.normal(size=n), "vz": rng.normal(size=n)}


def frames_text(counts):
    return [format_frame(1000 * k, BOX, atoms(n, k)) for k, n in enumerate(counts)]


@pytest.mark.parametrize("name", ["d.txt", "d.gz"])
@pytest.mark.parametrize("batch", [1, 50, 10**6])
def test_frames_roundtrip(tmp_path, name, batch):
    counts = [37, 0, 5, 120]
    path = write_dump(tmp_path / name, frames_text(counts))
    frames = list(iter_frames(path, batch_atoms=batch))
    assert [f.n_atoms for f in frames] == counts
    assert [f.timestep for f in frames] == [0, 1000, 2000, 3000]
    assert frames[0].boundary == ("pp", "ff", "pp")
    np.testing.assert_array_equal(frames[0].box, BOX)
    ref = atoms(120, 3)
    np.testing.assert_allclose(frames[3]["y"], ref["y"], rtol=1e-5)
    np.testing.assert_array_equal(frames[3]["type"], ref["type"])
    # a column subset, in the requested order
    sub = list(iter_frames(path, ["vx", "type"], batch_atoms=batch))
    np.testing.assert_array_equal(sub[3].data[:, 1], ref["type"])
    assert sub[3].columns == ("vx", "type")


def test_plain_and_gzip_agree_and_multimember(tmp_path):
    text = frames_text([10, 20, 30])
    plain = read_frames(write_dump(tmp_path / "a", text, compress=False))
    # a gzip file of two members (concatenated gzip streams)
    raw = gzip.compress("".join(text[:2]).encode()) + gzip.compress(text[2].encode())
    (tmp_path / "b.gz").write_bytes(raw)
    gz = read_frames(tmp_path / "b.gz")
    assert len(gz) == 3
    for a, b in zip(plain, gz):
        np.testing.assert_array_equal(a.data, b.data)


def test_streaming_gzip_path(tmp_path, monkeypatch):
    import scene.dump as dump

    path = write_dump(tmp_path / "s.gz", frames_text([300] * 6))
    whole = read_frames(path)
    monkeypatch.setattr(dump, "WHOLE_FILE_LIMIT", 0)     # force zlib streaming
    monkeypatch.setattr(dump, "CHUNK", 4096)             # refill many times per frame
    streamed = read_frames(path)
    assert len(streamed) == 6
    for a, b in zip(whole, streamed):
        np.testing.assert_array_equal(a.data, b.data)


def test_padded_columns_are_read(tmp_path):
    text = format_frame(5, BOX, atoms(8, 1)).replace(" ", "   ")
    text = text.replace("ITEM:   ", "ITEM: ").replace("BOX   BOUNDS", "BOX BOUNDS").replace("NUMBER   OF   ATOMS", "NUMBER OF ATOMS")
    text = text.replace("pp   ff   pp", "pp ff pp")
    path = write_dump(tmp_path / "p", [text])
    frame = read_frames(path)[0]
    np.testing.assert_allclose(frame["x"], atoms(8, 1)["x"], rtol=1e-5)


def test_run_files_in_timestep_order(tmp_path):
    (tmp_path / "dump").mkdir()
    for step in (100, 20, 3):
        write_dump(tmp_path / "dump" / f"flow.{step}.gz", [format_frame(step, BOX, atoms(4, step))])
    (tmp_path / "dump" / "flow.20.gz.tmp").write_text("a half-written file is not a dump")
    (tmp_path / "dump" / "flow.20").write_text("")              # a plain twin of a step is listed
    files = dump_files(tmp_path)
    assert [(s, f.name) for s, f in files] == [(3, "flow.3.gz"), (20, "flow.20"), (20, "flow.20.gz"),
                                               (100, "flow.100.gz")]
    assert [f.timestep for f in iter_run_frames([f for _, f in files])] == [3, 20, 100]
    assert dump_step("flow.7.gz") == 7 and dump_step("flow.7") == 7 and dump_step("flow.x.gz") is None


def _error(path, **kw):
    with pytest.raises(DumpError) as info:
        list(iter_frames(path, **kw))
    return info.value


def test_truncated_plain_file_names_file_and_frame(tmp_path):
    text = "".join(frames_text([50, 50, 50]))
    cut = text[: text.index("ITEM: TIMESTEP\n2000") + 300]     # inside frame 2's atoms
    path = tmp_path / "cut.txt"
    path.write_text(cut)
    good = []
    with pytest.raises(DumpError) as info:
        for f in iter_frames(path):
            good.append(f.timestep)
    assert good == [0, 1000]                       # the complete frames come first
    msg = str(info.value)
    assert str(path) in msg and "frame 2" in msg and "timestep 2000" in msg


def test_truncated_gzip_names_file_and_frame(tmp_path):
    path = write_dump(tmp_path / "cut.gz", frames_text([400, 400, 400]))
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * 0.8)])
    err = _error(path)
    assert str(path) in str(err) and err.frame == 2
    assert "truncated" in str(err)


def test_file_cut_inside_header(tmp_path):
    text = "".join(frames_text([5, 5]))
    path = tmp_path / "h.txt"
    path.write_text(text[: text.index("ITEM: TIMESTEP\n1000") + 30])
    err = _error(path)
    assert err.frame == 1 and str(path) in str(err)


@pytest.mark.parametrize("damage, words", [
    (lambda t: t.replace("NUMBER OF ATOMS\n6", "NUMBER OF ATOMS\n7"), "expected 7 atom lines"),
    (lambda t: t.replace("NUMBER OF ATOMS\n6", "NUMBER OF ATOMS\nsix"), "unreadable value"),
    (lambda t: t.replace("ITEM: BOX BOUNDS", "ITEM: BOKS"), "unknown header item"),
    (lambda t: t.replace(" vz", ""), "values, expected 8"),
])
def test_bad_frames(tmp_path, damage, words):
    text = frames_text([6, 6])
    text[1] = damage(text[1])
    path = write_dump(tmp_path / "bad.gz", text)
    err = _error(path)
    assert err.frame == 1 and str(path) in str(err) and words in str(err)


def test_non_numeric_value_and_missing_column(tmp_path):
    text = frames_text([6, 6])
    lines = text[1].split("\n")
    lines[12] = lines[12].replace(lines[12].split()[4], "1.2.3", 1)
    path = write_dump(tmp_path / "nan.txt", ["\n".join(lines)] + [], compress=False)
    path.write_text(text[0] + "\n".join(lines))
    err = _error(path, batch_atoms=10**6)
    assert err.frame == 1 and "frame 1" in str(err)
    err = _error(write_dump(tmp_path / "ok.txt", frames_text([3])), columns=["type", "mass"])
    assert "lacks column(s) mass" in str(err) and err.frame == 0
