"""Torque plot: one axes per limb, one line per joint carrying /control/tau, failed steps shaded."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.exceptions import MissingDataError
from wbc.model import RobotModel
from wbc.plots import RunLog, limb_of, torques_figure
from wbc.plots.torques import joints_by_limb


def test_every_icub_joint_has_its_limb():
    limbs = joints_by_limb(RobotModel.icub().actuated_joint_names)
    assert {limb: len(joints) for limb, joints in limbs.items()} == {
        "legs": 12, "torso": 3, "arms": 14, "head": 3}
    assert limbs["torso"] == ["torso_pitch", "torso_roll", "torso_yaw"]
    assert all(joint.startswith(("l_", "r_")) for joint in limbs["arms"] + limbs["legs"])
    assert limb_of("r_wrist_yaw") == "arms" and limb_of("l_ankle_roll") == "legs"
    assert limb_of("neck_yaw") == "head" and limb_of("gripper") == "other"


def test_lines_carry_each_joints_torque(standing_log):
    with RunLog(standing_log) as log:
        tau, joints, timeline = log.series("/control/tau"), log.actuated_joint_names, log.timeline
        figure = torques_figure(log)
    axes = figure.axes
    assert [ax.get_ylabel().split("\n")[0] for ax in axes] == ["legs", "torso", "arms", "head"]
    lines = [line for ax in axes for line in ax.get_lines()]
    assert len(lines) == len(joints) == 32
    assert sorted(line.get_label() for line in lines) == sorted(joints)
    for line in lines:
        column = joints.index(line.get_label())
        np.testing.assert_array_equal(line.get_xdata(), timeline)
        np.testing.assert_array_equal(line.get_ydata()[1:], tau[1:, column])  # row 0: no step
        assert line.get_drawstyle() == "steps-pre"
        assert line.get_linestyle() == ("--" if line.get_label().startswith("r_") else "-")
    assert np.abs(tau[1:]).max() > 0.1  # standing needs torque: the lines are not flat zeros
    assert axes[-1].get_xlabel() == "time [s]" and "[N·m]" in axes[0].get_ylabel()
    assert all(ax.get_xlim() == (timeline[0], timeline[-1]) for ax in axes)  # shared, no margin
    assert figure._suptitle.get_text() == "standing: input torque vector"
    assert not any(ax.patches for ax in axes)  # every QP of the run succeeded: nothing shaded


def test_failed_steps_are_shaded_on_every_limb(edited_log):
    def fail(file):
        success = file["control/success"][()]
        success[[5, 6, 12]] = False
        file["control/success"][...] = success

    with RunLog(edited_log(fail)) as log:
        timeline = log.timeline
        figure = torques_figure(log)
    for ax in figure.axes:
        spans = [patch.get_x() for patch in ax.patches], [patch.get_width() for patch in ax.patches]
        np.testing.assert_allclose(spans[0], [timeline[4], timeline[11]], atol=1e-12)
        widths = [timeline[6] - timeline[4], timeline[12] - timeline[11]]
        np.testing.assert_allclose(spans[1], widths, atol=1e-12)
    assert "failed QP (fallback torque)" in figure.axes[0].get_legend_handles_labels()[1]


def test_without_success_flags_the_torques_are_drawn_and_the_gap_said(edited_log):
    with RunLog(edited_log(lambda file: file.__delitem__("control/success"))) as log:
        figure = torques_figure(log)
    assert sum(len(ax.get_lines()) for ax in figure.axes) == 32
    assert any("/control/success" in text.get_text() for text in figure.texts)


def test_missing_torques_name_the_dataset(edited_log):
    with RunLog(edited_log(lambda file: file.__delitem__("control/tau"))) as log:
        with pytest.raises(MissingDataError, match="/control/tau"):
            torques_figure(log)


def test_missing_joint_names_are_said(edited_log):
    with RunLog(edited_log(lambda file: file.attrs.__delitem__("actuated_joint_names"))) as log:
        with pytest.raises(MissingDataError, match="actuated_joint_names"):
            torques_figure(log)
