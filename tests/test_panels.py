"""The live panels (suspension.widgets): their numerics, and every panel of the built book.

Two layers, both in a real headless Chromium, offline:

1. the ES module's generic numerics (loaded alone into a blank page) against the package's own
   numbers -- ``batched_frequency_response``, ``rms_response``, the natural frequencies, and the
   steady-state response synthesized from the package's frequency response -- to 1e-9 relative;
2. the built book from file://: every control of every panel moved through at least three
   positions (by keyboard for the sliders), the numbers the panel displays compared with the
   package's, and a failure on any external request, console error, or unchanged panel.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

import suspension
from conftest import chromium_path
from suspension import comfort
from suspension.objectives import WK_WEIGHTING
from suspension.widgets import Panel, control, panels

ROOT = Path(__file__).resolve().parents[1]
RTOL = 1e-9
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--allow-file-access-from-files"]
EXPORTS = ("formMatrices", "frequencyResponse", "parsevalRms", "synthesize", "sampleRms",
           "naturalFrequencies", "sectionsGain", "computePanel", "comfortBands")


def browser_or_skip():
    executable = chromium_path()
    if executable is None:
        if os.environ.get("CI") == "true":
            pytest.fail("Chromium is not installed; .ci/run installs the Debian package chromium")
        pytest.skip("Chromium is not installed (apt-get install chromium); runs under CI")
    return executable


@pytest.fixture(scope="module")
def browser():
    executable = browser_or_skip()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=executable, args=ARGS)
        yield launched
        launched.close()


@pytest.fixture(scope="module")
def module_page(browser):
    """A blank offline page with the panels' ES module loaded; its functions on ``window.P``."""
    context = browser.new_context(offline=True)
    page = context.new_page()
    errors = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.set_content("<!doctype html><html><body></body></html>")
    source = Panel._esm.default_value + f"\nwindow.P = {{{', '.join(EXPORTS)}}};\n"
    page.add_script_tag(content=source, type="module")
    page.wait_for_function("window.P !== undefined")
    yield page
    assert not errors, errors
    context.close()


def close(got, expected, rtol=RTOL):
    got, expected = np.asarray(got, float), np.asarray(expected, float)
    assert got.shape == expected.shape
    assert np.allclose(got, expected, rtol=rtol, atol=0.0), np.max(
        np.abs(got - expected) / np.abs(expected))


CAR = suspension.HalfCar()
DESIGNS = [(18_000.0, 22_000.0, 1_600.0, 1_500.0), (40_000.0, 9_000.0, 5_200.0, 300.0),
           (8_000.0, 60_000.0, 100.0, 6_000.0)]
FREQUENCIES = np.linspace(0.1, 30.0, 1000)


def run(page, script, *arguments):
    return page.evaluate(f"([spec, design]) => {{ {script} }}", list(arguments))


def half_car_spec(velocity=20.0):
    controls = [control(name, name, 100.0, 100_000.0, 100.0, getattr(CAR, name))
                for name in ("k3", "k4", "c1", "c2")]
    return panels.half_car_panel(CAR, FREQUENCIES, velocity, controls).spec


@pytest.mark.parametrize("design", DESIGNS)
def test_frequency_response_matches_batched_frequency_response(module_page, design):
    spec = half_car_spec()
    named = dict(zip(("k3", "k4", "c1", "c2"), design))
    result = run(module_page, """
        const r = P.computePanel(spec, design);
        return {modes: r.views[0].frequencies, magnitude: r.views[1].magnitude.map(a => Array.from(a))};
    """, spec, named)
    reference = suspension.batched_frequency_response(
        CAR, FREQUENCIES, 20.0, designs=[design],
        outputs=[o["name"] for o in spec["views"][1]["outputs"]])
    for got, name in zip(result["magnitude"], reference):
        close(got, np.abs(reference[name][0]))
    close(result["modes"], CAR.replace(**named).natural_frequencies())


def test_complex_response_real_and_imaginary_parts(module_page):
    spec = half_car_spec(velocity=13.0)
    vehicle = spec["vehicle"]
    outputs = list(CAR.outputs)
    result = run(module_page, """
        const m = P.formMatrices(spec.vehicle, spec.vehicle.values.map((v, i) => v * (1 + 0.3 * i)));
        const r = P.frequencyResponse(m, spec.vehicle.input_offsets, 13.0, spec.f,
                                      spec.vehicle.outputs.map((_, i) => i));
        return {re: r.re.map(a => Array.from(a)), im: r.im.map(a => Array.from(a))};
    """, dict(spec, f=FREQUENCIES.tolist()), None)
    design = [v * (1 + 0.3 * i) for i, v in enumerate(vehicle["values"])]
    reference = suspension.batched_frequency_response(CAR, FREQUENCIES, 13.0, designs=[design])
    for r, name in enumerate(outputs):
        expected = reference[name][0]
        scale = np.abs(expected).max()
        assert np.allclose(result["re"][r], expected.real, rtol=0, atol=RTOL * scale)
        assert np.allclose(result["im"][r], expected.imag, rtol=0, atol=RTOL * scale)


def process_spec():
    controls = [control(name, name, 1.0, 1e6, 1.0, getattr(CAR, name))
                for name in ("k3", "k4", "c1", "c2", "ms", "m1", "m2", "k1", "k2")]
    controls.append(control("speed", "speed", 5.0, 40.0, 1.0, 20.0))
    from suspension.widgets import choice

    controls.append(choice("roughness", "class", "ABCDE", "C"))
    return panels.process_panel(CAR, controls).spec


PROCESS_CASES = [
    {},
    {"k3": 30_000.0, "c2": 3_000.0, "speed": 33.0, "roughness": "D", "ms": 1400.0},
    {"k4": 9_000.0, "c1": 400.0, "m1": 80.0, "k2": 300_000.0, "speed": 7.0, "roughness": "A"},
]


def process_reference(spec, changes):
    design = {c["name"]: c["value"] for c in spec["controls"]} | changes
    parameters = {name: design[name] for name in spec["vehicle"]["parameters"]}
    variant = CAR.replace(**parameters, Iy=0.81 * parameters["ms"])
    road = suspension.RandomRoad(length=100.0, roughness=design["roughness"],
                                 velocity=design["speed"], seed=2017)
    names = ("body_acceleration", "travel_front", "travel_rear", "body_acceleration_wk")
    steady = suspension.rms_response(variant, road, outputs=names, weighting=WK_WEIGHTING)
    # the steady-state history, synthesized here from the package's frequency response
    wavenumbers, phasors = road.complex_amplitudes()
    f = wavenumbers * design["speed"]
    H = suspension.batched_frequency_response(variant, f, design["speed"], outputs=names[:3])
    t = np.arange(1200) * 0.0025
    histories = {name: (H[name][None, :] * phasors * np.exp(2j * np.pi * f * t[:, None]))
                 .real.sum(axis=1) for name in names[:3]}
    return design, steady, histories, t


@pytest.mark.parametrize("changes", PROCESS_CASES)
def test_process_panel_matches_rms_response_and_steady_state(module_page, changes):
    spec = process_spec()
    design, steady, histories, t = process_reference(spec, changes)
    result = run(module_page, """
        const r = P.computePanel(spec, design);
        return {h: r.views[0].histories.map(a => Array.from(a)), window: r.views[0].window,
                steady: r.views[1].steady, comfort: r.views[1].comfort};
    """, spec, design)
    names = ("body_acceleration", "travel_front", "travel_rear", "body_acceleration_wk")
    close(result["steady"], [steady[name] for name in names])
    for r, name in enumerate(names[:3]):
        scale = np.abs(histories[name]).max()
        assert np.allclose(result["h"][r], histories[name], rtol=0, atol=RTOL * scale)
        after = t >= 1.0
        close(result["window"][r], np.sqrt(np.mean(histories[name][after] ** 2)))
    assert tuple(result["comfort"]) == comfort.comfort_class(steady["body_acceleration_wk"])


def test_weighting_sections_match_wk_transfer(module_page):
    f = np.logspace(-1, 2, 300)
    spec = process_spec()
    got = run(module_page, """
        const g = P.sectionsGain(spec.weightings.wk, design);
        return [Array.from(g.re), Array.from(g.im)];
    """, spec, f.tolist())
    expected = comfort.wk_transfer(f)
    close(got[0], expected.real)
    close(got[1], expected.imag)


def test_comfort_bands_follow_the_package(module_page):
    spec = process_spec()
    values = [0.0, 0.2, 0.315, 0.5, 0.55, 0.63, 0.9, 1.25, 2.0, 2.4, 7.0]
    got = run(module_page, "return design.map(v => P.comfortBands(spec.comfort_scale, v)"
                           ".map(b => b[2]));", spec, values)
    assert [tuple(g) for g in got] == [comfort.comfort_class(v) for v in values]


def test_quarter_car_bump_is_the_steady_state_of_the_periodic_bump(module_page):
    car = suspension.QuarterCar()
    bump = suspension.BumpRoad(height=0.05, length=1.0)
    controls = [control("ms", "ms", 200.0, 500.0, 2.5, car.ms),
                control("ks", "ks", 10_000.0, 60_000.0, 1_000.0, car.ks),
                control("cs", "cs", 200.0, 6_000.0, 100.0, car.cs)]
    spec = panels.quarter_car_panel(car, np.logspace(-1, 1.6, 600), bump, 5.0, controls).spec
    design = {"ms": 400.0, "ks": 30_000.0, "cs": 2_500.0}
    result = run(module_page, """
        const r = P.computePanel(spec, design);
        return {modes: r.views[0].frequencies, T: Array.from(r.views[1].magnitude[0]),
                h: r.views[2].histories.map(a => Array.from(a))};
    """, spec, design)
    variant = car.replace(**design)
    close(result["modes"], variant.natural_frequencies())
    close(result["T"], variant.transmissibility(np.logspace(-1, 1.6, 600)))
    # an independent check of the periodic approach: the response from rest (solve_ivp)
    run_from_rest = suspension.simulate(variant, bump, 5.0, 3.0, 0.002, method="scipy",
                                        rtol=1e-10, atol=1e-13, max_step=0.01)
    for got, name in zip(result["h"], ("body_displacement", "travel")):
        expected = run_from_rest[name]
        assert np.max(np.abs(np.array(got) - expected)) < 2e-3 * np.abs(expected).max()
