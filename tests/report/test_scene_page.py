"""The report's scene page: a case kept with a scene diagram gets a page with the
underlay, the template outlines, the path and the point of rest, and where the
scene came from; a case without one gets none. Read back with pdftotext and
rendered with pdftoppm to check the underlay is drawn under the plot."""

from __future__ import annotations

import subprocess
from pathlib import Path

from PySide6.QtGui import QColor, QImage, QPainter

from otm.core.files.casefile import CaseDocument, read_example, save_document
from otm.core.files.scene_files import file_sha256
from otm.core.model.scene import Scene, Underlay, framed, scale_map
from otm.core.model.units import FOOT
from otm.gui.report import Report, write_pdf
from tests.report.test_report import tool


def dark_diagram(path: Path) -> None:
    """An image that is black but for a white border: drawn under the plot, the
    page there is grey."""
    image = QImage(800, 200, QImage.Format.Format_RGB32)
    image.fill(QColor("white"))
    painter = QPainter(image)
    painter.fillRect(20, 20, 760, 160, QColor("black"))
    painter.end()
    image.save(str(path))


def scene_for(image: Path) -> Scene:
    plan = scale_map((0, 0), (400, 0), 200 * FOOT)  # 2 px a foot
    return Scene(Underlay(str(image), file_sha256(image), framed(plan, (20, 100), (780, 100)),
                          ((0, 0), (400, 0)), 200 * FOOT, None, None,
                          ((20, 100), (780, 100)), 0.5, True))


def pdf_text(path: Path, first: int | None = None) -> str:
    args = [tool("pdftotext"), "-layout"]
    if first is not None:
        args += ["-f", str(first), "-l", str(first)]
    return subprocess.run([*args, str(path), "-"], capture_output=True, text=True,
                          check=True).stdout


def test_the_scene_page(tmp_path: Path, qapp) -> None:
    image = tmp_path / "diagram.png"
    dark_diagram(image)
    case = read_example()[0]
    scene = scene_for(image)
    plain = Report(case)
    with_scene = Report(case, scene=scene)
    assert with_scene.page_count("letter") == plain.page_count("letter") + 1
    pdf = tmp_path / "report.pdf"
    write_pdf(case, pdf, scene=scene)
    text = pdf_text(pdf)
    assert "The scene diagram" in text
    assert "Where the scene came from" in text
    assert "diagram.png" in text
    assert "200.00 ft between pixels (0, 0) and (400, 0)" in text
    page = next(i for i in range(1, 30) if "Where the scene came from" in pdf_text(pdf, i))
    png = tmp_path / "scene"
    subprocess.run([tool("pdftoppm"), "-png", "-r", "40", "-f", str(page), "-l", str(page),
                    str(pdf), str(png)], check=True)
    rendered = QImage(str(next(tmp_path.glob("scene*.png"))))
    greys = sum(1 for y in range(0, rendered.height(), 4) for x in range(0, rendered.width(), 4)
                if 90 < QColor(rendered.pixel(x, y)).value() < 170)
    assert greys > 200  # the black image at half opacity
    # Missing, the image is noted and not drawn.
    image.unlink()
    write_pdf(case, pdf, scene=scene)
    assert "diagram.png is missing; it is not drawn" in " ".join(pdf_text(pdf).split())


def test_otm_report_draws_the_scene_kept_with_the_case(tmp_path: Path) -> None:
    from tests.report.test_report import run_otm

    image = tmp_path / "diagram.png"
    dark_diagram(image)
    save_document(CaseDocument(read_example()[0], scene=scene_for(image)), tmp_path / "c.otm")
    done = run_otm("report", "c.otm", "-o", "c.pdf", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "Where the scene came from" in pdf_text(tmp_path / "c.pdf")
