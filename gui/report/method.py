"""The report's closing sections: the method and the interpretations this program
makes, and the audit block (inputs' digest, program and environment)."""

from __future__ import annotations

import math
import platform
from typing import TYPE_CHECKING, Final

import numpy as np
from PySide6 import __version__ as pyside_version

from otm.core.files.tables import (
    format_number,
)

from .blocks import Anchor, Block, Paragraph, heading
from .pages import PROGRAM
from .section_parts import plural
from .styles import H2
from .table import Col, Table

if TYPE_CHECKING:
    from .document import Report

AUTHORS: Final = "C. B. Hovey, M. L. Kaplan, R. L. Piziali"
PAPER_TITLE: Final = ("Occupant Trajectory Model using Case-Specific Accident Reconstruction "
                      "Data for Vehicle Position, Roll, and Yaw")


def _window_text(report: Report) -> str:
    windows = report.result.windows
    if not windows:
        return "This case has no admissible ejection time."
    parts = [f"{format_number(report.rolls(a), 2)}–{format_number(report.rolls(b), 2)}"
             for a, b in windows]
    return (f"This case has {plural(len(windows), 'admissible window')}, in rolls: "
            f"{', '.join(parts)}.")


def method_section(report: Report) -> list[Block]:
    """How the numbers are found, in this project's words, and every choice it makes."""
    case, res = report.case, report.result
    v = res.vehicle
    length = report.unit("length")
    tol = report.show(case.rest.tolerance, "length", 1, True)
    mu_min, mu_max = f"{case.slide.mu_min:g}", f"{case.slide.mu_max:g}"
    polyline_model = case.vehicle.path_model == "polyline"
    steps = [
        ("Vehicle motion (Eqs 1–10).",
         "The templates place the vehicle on the scene diagram: the distance travelled since "
         "the previous template, the lateral position, the roll and the yaw. One drag factor "
         "acting over the whole roll distance gives the speed at trip (Eq 1) and the time to "
         "rest (Eq 3); the vehicle slows at a constant rate, so the time at each template "
         "follows from how far along the path it is (Eqs 4–5). Between templates the path "
         "angle, roll and yaw change linearly with time, and the centre of mass is found by "
         "integrating speed and path angle (Eqs 6–9). Roll and yaw rates are the change "
         "between neighbouring templates over the time between them; the roll rate is "
         "scaled by the factor κ of Eq 10."),
        ("The occupant inside the vehicle (Eqs 11–23).",
         "The seat is a fixed point in the vehicle, given by χ, ρ and φ. Turning it with "
         "the vehicle's yaw and roll (Eq 18, and the seat offset this project writes as "
         "Eq 20) places it relative to the centre of mass; its velocity in the scene "
         "(Eq 13) adds the vehicle's own velocity, any motion of the occupant along the "
         "vehicle, and the rotation of the seat about the centre of mass (Eq 23)."),
        ("Leaving through the portal (Eqs 27–32).",
         "The chosen opening — on the side that leads the roll or on the trailing side — "
         "is clear of the ground for part of each turn only (Eqs 27–28). The occupant must "
         "travel γ inside the vehicle to reach it; how long the opening has been clear, and "
         "the most the roll can push them outward (Eqs 29–31), give an outward speed "
         "(Eq 32) that is added to the seat's velocity."),
        ("Flight and slide (Eqs 24–26, 33–38).",
         "From the seat's position at that moment (Eq 33) the occupant flies without air "
         "drag to the first contact with the ground (Eqs 24–26, 34–37). The horizontal "
         "speed is kept through the landing; the slide that follows runs along the "
         "direction of travel until friction stops it (Eq 38)."),
        ("Matching the point of rest.",
         "Every ejection time is tried, no more than a millisecond apart over the whole "
         "roll. For each one the program measures how far the computed points of rest are "
         "from the actual one; the times at which that distance has a local minimum within "
         "the tolerance are the solutions, each refined to a microsecond."),
    ]
    out: list[Block] = [Anchor("method"), heading("Method", before=0.0)]
    out.append(Paragraph(f"OTM applies the occupant trajectory model of {AUTHORS}, "
                         f"__{PAPER_TITLE}__, to this case. The equation numbers below are "
                         "the paper's. The program only computes; every input is the "
                         "reconstructionist's and is listed on the inputs page."))
    for i, (head, text) in enumerate(steps, 1):
        out.append(Paragraph(f"**{head}** {text}", bullet=f"{i}."))
    out.append(heading("Interpretations this program makes", H2))
    out.append(Paragraph("Where the paper leaves a choice open, the program settles it as "
                         "follows; the values are this case's.", after=4.0))
    path_text = (
        "The path model is polyline: the path angle is constant along each straight line "
        "between templates, so the path passes through every template. "
        if polyline_model else
        "The path model is interpolated, as in the paper: the path angle changes linearly "
        "in time, so the integrated path does not pass exactly through the templates. ")
    apart = math.hypot(v.path_end_x - v.rest_x, v.path_end_y - v.rest_y)
    path_text += (f"Here the path ends at {report.point(v.path_end_x, v.path_end_y)} and the "
                  f"last template is at {report.point(v.rest_x, v.rest_y)}, "
                  f"{report.show(apart, 'length', 1, True)} apart.")
    if not polyline_model:
        path_text += " The polyline model would make the path pass through every template."
    if case.vehicle.scale_roll_rate:
        kappa_text = (f"κ = {v.roll_rate_scale_eq10:.5f} is applied: the roll from the first "
                      f"to the last template "
                      f"({format_number(math.degrees(v.total_roll), 1)}°) over the integral of "
                      f"the unscaled roll rate ({format_number(math.degrees(v.integrated_roll), 1)}"
                      "°). ")
    else:
        kappa_text = (f"κ is off: the roll rate is used as interpolated (κ = 1; Eq 10 would "
                      f"give {v.roll_rate_scale_eq10:.5f}). ")
    kappa_text += ("κ multiplies the roll rate wherever the model uses it (the rotation of "
                   "Eq 23 and Eqs 29 and 31); it changes neither the roll angle nor the yaw "
                   "rate.")
    choices = [
        ("Roll distance and path angle.",
         f"The roll distance is the sum of the templates' Δs "
         f"({report.show(v.roll_distance, 'length', 1, True)} here); a template's path angle "
         "is asin(Δy/Δs) when Δs and y are given, atan2(Δy, Δx) when x and y are."),
        ("Path model.", path_text),
        ("Roll-rate scale κ.", kappa_text),
        ("Admissible windows.",
         "An ejection is possible only while the portal's window of Eqs 27–28 is open and "
         "the seat is above the ground. Outside these windows there is no trajectory and "
         f"the curves of Figs 5 and 6 have gaps. {_window_text(report)}"),
        ("The μ segment and μ*.",
         f"For one ejection time, every friction from μ_min = {mu_min} to μ_max = {mu_max} "
         "gives a point of rest; together they form a segment along the landing direction. "
         "The miss D(t) is the distance from the actual point of rest to that segment, and "
         "μ* is the friction at the segment's point nearest to it. Slide and total distance "
         "are given at μ*; a μ* equal to μ_min or μ_max means the nearest point is an end of "
         "the segment."),
        ("Tolerance.",
         f"A solution is a local minimum of D(t) no larger than the tolerance, {tol} here. "
         "Larger minima are listed as near misses and never counted as solutions; a minimum "
         "at the edge of a window counts only if D there is within the tolerance."),
        ("Slide.",
         "If a landing is so steep that the base of the slide formula of Eq 38 is negative, "
         "the occupant does not slide (the base is not squared into a slide)."),
        ("Units.",
         f"The model computes in SI units with g = 9.80665 m/s²; the report shows the "
         f"case's units ({length} and {report.unit('road_speed')}). Roll numbers are "
         "|θ|/360°; the roll direction is named beside them."),
    ]
    for head, text in choices:
        out.append(Paragraph(f"**{head}** {text}", bullet="•"))
    out.append(heading("Reference", H2))
    out.append(Paragraph(f"{AUTHORS}: __{PAPER_TITLE}__. Piziali and Associates, Inc."))
    return out


def audit_section(report: Report) -> list[Block]:
    """Program, version, date and time, and the SHA-256 of the inputs."""
    cols = (Col(align="left"), Col(align="left", wrap=True))
    rows = [
        ["program", PROGRAM],
        ["version", report.version],
        ["report made", report.time_text],
        ["case", report.title],
        ["SHA-256 of the inputs", report.digest],
        ["", "computed over the case's inputs in a canonical form: the .otm file's JSON "
         "without a kept run, keys sorted, no spaces, UTF-8, every number "
         "rounded to 15 and then 12 significant digits; a workbook re-saved by a spreadsheet "
         "program (which keeps 15 digits) gives the same hash"],
    ]
    rows += [[name, value] for name, value in environment()]
    table = Table(cols, rows, zebra=False, keep=True, stretch=True)
    return [
        Anchor("audit"), heading("Audit", before=10.0),
        Paragraph("Two reports with the same SHA-256 were made from the same inputs; made "
                  "with the same version of the program, they show the same numbers."),
        table,
    ]




def environment() -> list[tuple[str, str]]:
    """The software that made the report, for the audit block."""
    return [("Python", platform.python_version()), ("Qt for Python", pyside_version),
            ("numpy", np.__version__)]
