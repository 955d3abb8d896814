"""Lifecycle node for the Dynamixel servos: joint_targets in, joint_states and diagnostics out.

configure = open the port, ping every servo, read positions; activate = registers, torque on,
slow move to the rest posture, then follow `joint_targets`; deactivate / shutdown / Ctrl-C =
torque off. With `autostart` the node runs configure and activate itself, because the pip ROS
route has no `ros2 lifecycle` CLI; for the same reason `~/reset` (std_srvs/Trigger) leaves a
latched ESTOP / LIMP / FAULT through the activation path (registers, torque on, homing from the
present positions) without a restart. All numbers live in DynamixelBus and SafetyMonitor.

Failing safe and saying why: rclpy turns an exception in a transition callback into ERROR
without a word, so every transition logs its exception first and `on_error` then turns torque
off and confirms it. A servo whose status packets carry the alert bit has its Hardware Error
Status read at once; any set bit latches FAULT with torque off on every servo, and activation
(so `~/reset` too) is refused while any servo still reports an error.
"""

import functools
import sys
import time
import traceback
from collections.abc import Callable

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.lifecycle import Node, State, TransitionCallbackReturn
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from salamander_hw import hw_params
from salamander_hw.dynamixel_bus import DynamixelBus, DynamixelError, ServoFaultError, ServoHealth
from salamander_hw.safety import LATCHED, Mode, SafetyMonitor, order_targets
from salamander_policy.node_main import run_node
from salamander_policy.qos import STREAM

HEALTH_EVERY = 5  # control cycles between two round-robin health reads (one servo each)


def logged_transition(
    callback: Callable[["DynamixelNode", State], TransitionCallbackReturn],
) -> Callable[["DynamixelNode", State], TransitionCallbackReturn]:
    """Log what a transition callback raised, then return ERROR so that rclpy runs `on_error`.

    rclpy catches the exception itself and returns ERROR with nothing logged.
    """

    @functools.wraps(callback)
    def transition(node: "DynamixelNode", state: State) -> TransitionCallbackReturn:
        try:
            return callback(node, state)
        except Exception as exc:  # reported here, handled by on_error
            node.get_logger().error(f"{callback.__name__} raised {type(exc).__name__}: {exc}\n"
                                    f"{traceback.format_exc()}")
            return TransitionCallbackReturn.ERROR

    return transition


class DynamixelNode(Node):
    """Owns the bus; one timer does read -> safety step -> write, so the bus has one user."""

    def __init__(self) -> None:
        """Declare parameters and the always-present interfaces; the bus waits for configure."""
        super().__init__("dynamixel_node")
        hw_params.declare(self)
        self.settings = hw_params.read(self)
        self.bus: DynamixelBus | None = None
        self.monitor = SafetyMonitor(self.settings.safety)
        self.names = [j.name for j in self.settings.bus.joints]
        self.torque_on = False
        self.active = False  # lifecycle state is active: the only state in which reset may home
        self.present = None
        self.health: dict[int, ServoHealth] = {}
        self.cycle = 0
        self.timer = None
        self.state_pub = self.create_publisher(JointState, "joint_states", 10)
        self.diag_pub = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        # keep-last 1: only the newest target matters; RELIABLE so that `ros2 topic pub` and the
        # TG node, both reliable, match.
        self.create_subscription(JointState, "joint_targets", self.on_targets, STREAM)
        self.create_service(Trigger, "~/emergency_stop", self.on_emergency_stop)
        self.create_service(Trigger, "~/reset", self.on_reset)
        self.create_timer(1.0, self.publish_diagnostics)

    # lifecycle ---------------------------------------------------------------------------------

    @logged_transition
    def on_configure(self, state: State) -> TransitionCallbackReturn:
        """Open the port, check every servo, read where the joints are."""
        self.bus = DynamixelBus(self.settings.bus)
        try:
            self.bus.open()
            self.bus.ping_all()
            self.present = self.bus.read_state().position
        except DynamixelError as exc:
            self.get_logger().error(f"configure failed: {exc}")
            self.bus.torque_off_failsafe()
            self.bus.close()
            self.bus = None
            return TransitionCallbackReturn.FAILURE
        self.get_logger().info(f"{len(self.names)} servos found on {self.settings.bus.port}")
        return TransitionCallbackReturn.SUCCESS

    @logged_transition
    def on_activate(self, state: State) -> TransitionCallbackReturn:
        """Start the loop: registers, torque on, homing from the present positions, follow."""
        try:
            self.start_loop()
        except DynamixelError as exc:
            self.get_logger().error(f"activate failed: {exc}")
            self.stop_loop()
            self.monitor.deactivate()
            return TransitionCallbackReturn.FAILURE
        self.active = True
        return super().on_activate(state)

    @logged_transition
    def on_deactivate(self, state: State) -> TransitionCallbackReturn:
        """Stop the loop and turn torque off."""
        self.active = False
        self.stop_loop()
        self.monitor.deactivate()
        return super().on_deactivate(state)

    def on_cleanup(self, state: State) -> TransitionCallbackReturn:
        """Close the port."""
        if self.bus is not None:
            self.bus.close()
            self.bus = None
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: State) -> TransitionCallbackReturn:
        """Torque off and close, from whatever state."""
        self.active = False
        self.release()
        return TransitionCallbackReturn.SUCCESS

    def on_error(self, state: State) -> TransitionCallbackReturn:
        """A transition raised (logged by `logged_transition`): torque off, confirmed, port closed.

        SUCCESS takes the node to unconfigured, from where configure may be tried again.
        """
        self.active = False
        self.stop_loop()
        self.monitor.deactivate()
        self.on_cleanup(state)
        self.get_logger().error("transition error: torque off, port closed, node unconfigured")
        return TransitionCallbackReturn.SUCCESS

    def start_loop(self) -> None:
        """Registers, goals = present (no jump), torque on, Bus Watchdog, then home and follow.

        Shared by lifecycle activation and `~/reset`, so a reset is exactly a re-activation.
        `configure` also clears a Bus Watchdog that expired while the loop was stopped. Raises
        DynamixelError before the mode machine is touched, so a failed start stays latched;
        ServoFaultError, before anything is written, while any servo reports a hardware error.
        """
        self.bus.require_no_hardware_error()
        self.bus.configure()
        self.present = self.bus.read_state().position
        self.bus.write_goal_positions(self.present)
        self.bus.set_torque(True)
        self.bus.arm_watchdog()
        self.torque_on = True
        self.monitor.activate(self.present, time.monotonic())
        self.timer = self.create_timer(1.0 / self.settings.control_rate_hz, self.control_cycle)
        self.get_logger().info("torque on, moving to the rest posture")

    def stop_loop(self) -> list[int]:
        """Cancel the control timer and turn torque off (never raises); returns unconfirmed IDs."""
        if self.timer is not None:
            self.destroy_timer(self.timer)
            self.timer = None
        unconfirmed = self.torque_off() if self.bus is not None else []
        self.torque_on = False
        return unconfirmed

    def torque_off(self) -> list[int]:
        """Torque off on every servo (broadcast, then one acknowledged write each), logged either way."""
        unconfirmed = self.bus.torque_off_failsafe()
        if unconfirmed:
            self.get_logger().error(f"torque off not confirmed by IDs {unconfirmed}")
        else:
            self.get_logger().info("torque off, confirmed by every servo")
        return unconfirmed

    def release(self) -> None:
        """Torque off and close the port; used on shutdown and Ctrl-C."""
        self.stop_loop()
        self.on_cleanup(None)

    # callbacks ---------------------------------------------------------------------------------

    def on_targets(self, msg: JointState) -> None:
        """Store targets by joint name; staleness is judged on arrival time (steady clock)."""
        targets = order_targets(msg.name, msg.position, self.names)
        if targets is None:
            self.get_logger().warning("joint_targets without all joints or not finite: ignored")
            return
        self.monitor.on_targets(targets, time.monotonic())

    def on_emergency_stop(self, request: Trigger.Request, response: Trigger.Response):
        """Latch torque off now; only `~/reset` or re-activation (deactivate, activate) releases it."""
        self.monitor.emergency_stop()
        if self.bus is not None:
            unconfirmed = self.torque_off()
            response.message = (
                f"torque off; unconfirmed IDs {unconfirmed}"
                if unconfirmed
                else "torque off on every servo; call ~/reset (or re-activate) to resume"
            )
        self.torque_on = False
        self.get_logger().warning("emergency stop")
        response.success = True
        return response

    def on_reset(self, request: Trigger.Request, response: Trigger.Response):
        """Leave ESTOP / LIMP / FAULT by re-homing from the present positions (= re-activation).

        Refused outside the lifecycle state active (torque must not come on while the node is
        inactive), when nothing is latched (re-homing a walking robot would stop its gait) and
        while any servo reports a hardware error (the reason names the servo and the bit).
        The service runs in the executor that runs the control timer, so the bus keeps one user.
        """
        mode = self.monitor.mode
        response.success = False
        if not self.active or self.bus is None:
            response.message = "not active: configure and activate the node first"
        elif mode not in LATCHED:
            response.message = f"nothing to reset: mode {mode.value}"
        else:
            self.stop_loop()
            try:
                self.start_loop()
            except DynamixelError as exc:
                unconfirmed = self.stop_loop()
                verb = "refused" if isinstance(exc, ServoFaultError) else "failed"
                response.message = f"reset {verb}, still {mode.value}: {exc}" + (
                    f"; torque off unconfirmed by IDs {unconfirmed}" if unconfirmed else ""
                )
            else:
                response.success = True
                response.message = f"left {mode.value}: torque on, moving to the rest posture"
        # rclpy fixes a log call site's severity on its first call: one call per severity.
        if response.success:
            self.get_logger().info(f"reset: {response.message}")
        else:
            self.get_logger().warning(f"reset: {response.message}")
        return response

    def control_cycle(self) -> None:
        """Read, decide, write: one bus round per timer tick."""
        now = time.monotonic()
        self.cycle += 1
        mode_before = self.monitor.mode  # the bus round below may already latch FAULT
        try:
            reading = self.bus.read_state()
            self.present = reading.position
            self.monitor.on_comm(True)
            self.publish_state(reading)
            if reading.alerted:  # the alert bit says only "an error": the register says which
                for servo_id, error in self.bus.hardware_errors(reading.alerted).items():
                    self.monitor.on_hardware_error(servo_id, error)
            if self.cycle % HEALTH_EVERY == 0:
                health = self.bus.next_health()
                self.health[health.servo_id] = health
                self.monitor.on_health(health.servo_id, health.watchdog_expired)
                self.monitor.on_hardware_error(health.servo_id, health.hardware_error)
        except DynamixelError as exc:
            self.get_logger().warning(f"bus: {exc}", throttle_duration_sec=1.0)
            self.monitor.on_comm(False, str(exc))
        command = self.monitor.step(self.present, now)
        if self.monitor.mode is not mode_before:
            self.log_mode()
        if not command.torque:
            if self.torque_on:
                self.stop_loop()
            return
        try:
            self.bus.write_goal_positions(command.goal)
        except DynamixelError as exc:
            self.get_logger().warning(f"bus: {exc}", throttle_duration_sec=1.0)
            self.monitor.on_comm(False, str(exc))

    def log_mode(self) -> None:
        """One line per mode change; FAULT at error severity (one call site per severity)."""
        text = f"{self.monitor.mode.value}: {self.monitor.reason}"
        if self.monitor.mode is Mode.FAULT:
            self.get_logger().error(text)
        else:
            self.get_logger().info(text)

    def publish_state(self, reading) -> None:
        """joint_states in the joint order of the paper."""
        msg = JointState()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.name = self.names
        msg.position = reading.position.tolist()
        msg.velocity = reading.velocity.tolist()
        msg.effort = reading.current.tolist()  # motor current [A], not torque
        self.state_pub.publish(msg)

    def publish_diagnostics(self) -> None:
        """One status for the node's mode, one per servo from the round-robin health reads."""
        array = DiagnosticArray()
        array.header.stamp = self.get_clock().now().to_msg()
        mode = self.monitor.mode
        bad = mode in (Mode.FAULT, Mode.ESTOP, Mode.LIMP)
        counters = self.bus.counters if self.bus is not None else None
        values = {"mode": mode.value, "cycles": self.cycle}
        if counters is not None:
            values.update(retries=counters.retries, failures=counters.failures)
        array.status.append(status(self.get_name() + ": bus", bad, self.monitor.reason, values))
        for h in self.health.values():
            array.status.append(
                status(
                    f"{self.get_name()}: {h.name} (ID {h.servo_id})",
                    bool(h.hardware_error),
                    h.error_text or "OK",
                    {
                        "voltage_V": f"{h.voltage:.1f}",
                        "temperature_C": h.temperature,
                        "hardware_error": h.hardware_error,
                    },
                )  # fmt: skip
            )
        self.diag_pub.publish(array)


def status(name: str, error: bool, message: str, values: dict) -> DiagnosticStatus:
    """A DiagnosticStatus with its key/values as strings."""
    level = DiagnosticStatus.ERROR if error else DiagnosticStatus.OK
    kv = [KeyValue(key=k, value=str(v)) for k, v in values.items()]
    return DiagnosticStatus(level=level, name=name, message=message, values=kv)


def autostart(node: DynamixelNode) -> bool:
    """Configure and activate without the lifecycle CLI; False if either transition failed."""
    success = TransitionCallbackReturn.SUCCESS
    return node.trigger_configure() == success and node.trigger_activate() == success


def start(node: DynamixelNode) -> bool:
    """With `autostart`, configure and activate before spinning; False (exit 1) if that fails."""
    if node.settings.autostart and not autostart(node):
        node.get_logger().fatal("autostart failed: the node is not active (the cause is logged above)")
        return False
    return True


def main(args: list[str] | None = None) -> int:
    """Run the node; torque goes off however it ends. Exit code 1 if autostart fails."""
    return run_node(DynamixelNode, args, name="dynamixel_node", start=start, close=DynamixelNode.release)


if __name__ == "__main__":
    sys.exit(main())
