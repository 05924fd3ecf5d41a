"""Contact force plot: simulator normal forces summed per contact group, controller force norms."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.exceptions import MissingDataError
from wbc.model import RobotModel
from wbc.plots import RunLog, contact_forces_figure, contact_group
from wbc.plots.contact_forces import grouped_normal_forces, soft_finger_contacts


def test_contact_groups_strip_the_trailing_number():
    assert [contact_group(n) for n in ("lf1", "rf4", "seat_2", "box-10", "l_gluteal", "7")] == [
        "lf", "rf", "seat", "box", "l_gluteal", "7"]


def test_groups_sum_the_vertical_forces(standing_log):
    with RunLog(standing_log) as log:
        contacts = soft_finger_contacts(log)
        groups = grouped_normal_forces(log)
        forces = {c: log.series(f"/constraints/{c}/force") for c in contacts}
    feet = [f"{side}f{i}" for side in "lr" for i in range(1, 5)]
    assert sorted(contacts) == sorted(["hand_obstacle", *feet])
    assert sorted(groups) == ["hand_obstacle", "lf", "rf"]
    members, total = groups["lf"]
    assert members == ["lf1", "lf2", "lf3", "lf4"]
    np.testing.assert_allclose(total, sum(forces[c][:, 2] for c in members), rtol=0, atol=1e-12)
    # the feet carry the robot: Σ f_z = m (g + z̈_CoM) ≈ m g while standing (z̈_CoM small)
    weight = RobotModel.icub().total_mass * 9.81
    carried = groups["lf"][1][1:] + groups["rf"][1][1:]
    np.testing.assert_allclose(carried, weight, rtol=5e-3)  # measured: 0.14 %
    np.testing.assert_array_equal(groups["hand_obstacle"][1], 0.0)  # 5-8 cm away: no force


def test_lines_carry_groups_and_controller_norms(standing_log):
    with RunLog(standing_log) as log:
        groups = grouped_normal_forces(log)
        commanded = {c: log.series(f"/control/contacts/{c}/force")
                     for c in log.children("/control/contacts")}
        figure = contact_forces_figure(log)
    lines = figure.axes[0].get_lines()
    solid = [line for line in lines if line.get_linestyle() == "-"]
    dashed = [line for line in lines if line.get_linestyle() == "--"]
    assert len(solid) == len(groups) == 3 and len(dashed) == len(commanded) == 8
    by_label = {line.get_label(): line for line in lines}
    np.testing.assert_array_equal(by_label["lf* (4): Σ f_z (simulator)"].get_ydata()[1:],
                                  groups["lf"][1][1:])
    assert "hand_obstacle: f_z (simulator)" in by_label
    for name, force in commanded.items():
        line = by_label[f"{name}: ‖f‖ (controller)"]
        np.testing.assert_allclose(line.get_ydata()[1:], np.linalg.norm(force[1:], axis=1))
        assert line.get_color() == by_label[f"{name[:2]}* (4): Σ f_z (simulator)"].get_color()
    assert figure.axes[0].get_ylabel() == "force [N]"


def test_controller_forces_alone_are_drawn(edited_log):
    with RunLog(edited_log(lambda file: file.__delitem__("constraints"))) as log:
        figure = contact_forces_figure(log)
    assert len(figure.axes[0].get_lines()) == 8
    assert any("/constraints/<contact>/force" in text.get_text() for text in figure.texts)


def test_no_contact_force_names_the_dataset(edited_log):
    def strip(file):
        del file["constraints"], file["control/contacts"]

    with RunLog(edited_log(strip)) as log:
        with pytest.raises(MissingDataError, match="/constraints/<contact>/force"):
            contact_forces_figure(log)
