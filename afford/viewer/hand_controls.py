"""The operator's hand in the live viewer: a gizmo to drag and a gripper button.

Only a client that may drive (afford.viewer.drive_gate) moves the hand or the gripper. The
gate drops a watching client's drags and clicks before viser reads them; should one reach
these callbacks all the same, the drag is undone before viser sends it on to the other
pages and the click is ignored, both counted as refused.
"""

from __future__ import annotations

from typing import Any

from afford.viewer.drive_gate import DriveGate

WATCHING = ("**watching**: this page does not drive the hand; open the address that "
            "`afford run` printed to drive it")


class HandControls:
    """The hand target as last accepted (`position`, [m, base]) and the gripper (`grip`, 0/1).

    The callbacks run on viser's event loop (async), in the order the messages came.
    """

    def __init__(self, server: Any, gate: DriveGate, start: tuple[float, float, float]):
        self.gate = gate
        self.position = tuple(float(v) for v in start)
        self.grip = 0.0
        self._gizmo = server.scene.add_transform_controls("/operator/hand", scale=0.15,
                                                          disable_rotations=True, position=start)
        self._button = server.gui.add_button("Close the gripper")
        self._gizmo.on_update(self._dragged)
        self._button.on_click(self._clicked)
        server.on_client_connect(self._greet)

    def move(self, position: tuple[float, float, float]) -> None:
        """Move the hand target, as a drag by a driving page does (from the viewer's own side)."""
        self.position = tuple(float(v) for v in position)
        self._gizmo.position = self.position

    def toggle(self) -> None:
        """Close or open the gripper, as a click by a driving page does."""
        self.grip = 1.0 - self.grip
        self._button.label = "Open the gripper" if self.grip else "Close the gripper"

    async def _dragged(self, event: Any) -> None:
        if self.gate.may_drive(event.client_id):  # the gate let through only finite poses
            self.position = tuple(float(v) for v in event.target.position)
        elif event.phase == "update":
            self.gate.refuse()
            self._gizmo.position = self.position  # viser applied the drag: put the gizmo back

    async def _clicked(self, event: Any) -> None:
        if self.gate.may_drive(event.client_id):
            self.toggle()
        else:
            self.gate.refuse()

    def _greet(self, client: Any) -> None:
        if not self.gate.may_drive(client.client_id):
            client.gui.add_markdown(WATCHING)
