"""The replay's parameters (one table) and the options they make, validated (ROS-free).

:data:`PARAMETERS` is the one description of ``vicon_replay``'s parameters: the node declares
them from it, ``--help`` prints it, and the README's table is generated from it
(``python -m vicon_replay.replay_options``). :class:`ReplayOptions` is what the node runs with,
checked here rather than in the node: times in s of bag time, rates in Hz of wall time.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from origami_msgs_py import contract
from origami_msgs_py.parameters import ParameterError, ParameterSpec, check, markdown_table

NODE_NAME = "vicon_replay"
SUMMARY = (
    "Replays a bag's recorded messages at their recorded timing (x rate), with /clock, the "
    "measured hinge states and the latched release."
)

P = ParameterSpec
PARAMETERS: tuple[ParameterSpec, ...] = (
    P("bag", "string", "", "Bag directory, `.mcap`/`.db3` file, or ROS 1 `.bag`", required=True,
      placeholder="<bag directory or file>"),
    P("rate", "double", 1.0, "Speed factor (1 = recorded timing); no jump when changed",
      positive=True, runtime=True),
    P("loop", "bool", False, "Start over at the window's beginning after its end"),
    P("start_offset", "double", 0.0, "Skip this much bag time from the bag start", unit="s",
      minimum=0.0),
    P("duration", "double", 0.0, "Play at most this much bag time; 0 = to the end", unit="s",
      minimum=0.0),
    P("until", "double", 0.0, "Stop at this bag time from the bag start; 0 = the end (the "
      "earlier of duration/until wins)", unit="s", minimum=0.0),
    P("start_paused", "bool", False, "Wait for `~/resume` or `~/step` before playing"),
    P("clock_frequency", "double", 100.0, "`/clock` rate (wall time); 0 = no `/clock`. `/clock` "
      "follows bag time x rate, never passes an unpublished message, holds at the last stamp at "
      "the end", unit="Hz", minimum=0.0),
    P("topics", "string_array", (), "Topics to replay, each in the bag (else error); empty = all"),
    P("topics_regex", "string", "", "Also replay topics matching this regex (`re.search`)"),
    P("remap", "string_array", (), "Topic renames, each `from:=to` (standard `-r` remapping "
      "works too)"),
    P("qos_overrides", "string", "", "YAML file in `ros2 bag play --qos-profile-overrides-path` "
      "format (reliability, durability, history keep_last, depth)"),
    P("derive_hinge_states", "bool", True, "Publish `/measured/hinge_states` derived from the "
      "panel poses with the simulator's hinge frames when the bag has poses but no hinge states"),
    P("model", "string", "", "Model file with the hinge frames; empty = the simulator's shipped "
      "`prototype.yaml`"),
    P("subject", "string", contract.SUBJECT, "Vicon subject of the measured panels "
      "(`/vicon/<subject>/P1..P4`)"),
    P("rig", "string", "", "Rig description (YAML): read the lab's topics (TransformStamped, "
      "PoseStamped, `/tf`, markers) through it, registered (the stored registration, else one "
      "from this bag's motion), and publish the model panel frames on `/vicon/<subject>/P1..P4`"
      "; empty = the bag holds the contract's topics"),
    P("seek_to", "double", 0.0, "Seek target from the bag start; setting it seeks at once, "
      "`~/seek` seeks to it again", unit="s", minimum=0.0, runtime=True),
    P("realtime_priority", "integer", 0, "SCHED_FIFO priority of the replay thread; needs "
      "root/CAP_SYS_NICE; 0 = off", minimum=0, maximum=99),
    P("summary_file", "string", "", "Also write the end-of-replay summary to this JSON file "
      "(counts per topic, release stamp)"),
    P("overwrite", "bool", False, "Replace an existing `summary_file` (else refuse to start)"),
)


@dataclass(frozen=True)
class ReplayOptions:
    """What the replay node runs with (see :data:`PARAMETERS` for each field's meaning)."""

    bag: str
    rate: float = 1.0
    loop: bool = False
    start_offset: float = 0.0
    duration: float = 0.0
    until: float = 0.0
    start_paused: bool = False
    clock_frequency: float = 100.0
    topics: tuple[str, ...] = ()
    topics_regex: str = ""
    remap: tuple[str, ...] = ()
    qos_overrides: str = ""
    derive_hinge_states: bool = True
    model: str = ""
    subject: str = contract.SUBJECT
    rig: str = ""
    seek_to: float = 0.0
    realtime_priority: int = 0
    summary_file: str = ""
    overwrite: bool = False

    @classmethod
    def from_parameters(cls, given: Mapping[str, Any]) -> ReplayOptions:
        """Options from parameter values (``None`` or absent = the default), validated.

        Raises:
            ParameterError: A wrong type, a value out of range, or values that contradict each
                other; one line naming the parameter.
        """
        options = cls(**check(PARAMETERS, given))
        options.validate()
        return options

    def validate(self) -> None:
        """Checks across parameters (single values are checked by their table rows; the
        regex and the remap rules by :mod:`origami_msgs_py.bagio.selection`, which reads them).

        Raises:
            ParameterError: Naming the parameter(s).
        """
        if self.until > 0.0 and self.until <= self.start_offset:
            raise ParameterError(
                f"parameter until:={self.until} must be after start_offset:={self.start_offset} "
                "(s from the bag start)"
            )
        if self.rig and self.model:
            raise ParameterError(
                f"parameter model:={self.model} with rig:={self.rig}: the rig description names "
                "its model (model.file, sector_angle_deg); give one of them"
            )


if __name__ == "__main__":
    print(markdown_table(PARAMETERS), end="")
