// The 3D view: renderer, camera with presets, orbit controls, modest lights (software WebGL must
// keep up), one RobotFigure per robot, tool paths and disturbance markers. update() pulls the
// interpolated state from the sample store and sets the dirty flag; render() draws only when dirty.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { RobotFigure } from "./robot_figure.js";
import { ToolPath, exaggerated } from "./tool_paths.js";
import { DisturbanceMarkers } from "./disturbance_markers.js";
import { interpolate } from "./playback.js";
import { robotColor, robotDash } from "./robot_colors.js";
import { geometry, actuatorPositions, forwardKinematics } from "../model/kinematics.js";

const GHOST_OPACITY = 0.35;
const TRACE_POINTS = 4096;

export class SceneView {
  /** @param {HTMLCanvasElement} canvas */
  constructor(canvas) {
    this.canvas = canvas;
    this.renderer =
      new THREE.WebGLRenderer({ canvas, antialias: false, powerPreference: "low-power", preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 1.5));
    this.renderer.setClearColor(0xf3f4f6);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 20);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.addEventListener("change", () => (this.dirty = true));
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x7a8594, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(1, -1.5, 2);
    this.scene.add(sun);
    this.figures = new Map();  // robot id → RobotFigure
    this.traces = new Map();   // robot id → ToolPath of its actual tool tip
    this.exaggeration = 1;
    this.traceSeconds = 4;
    this.dirty = true;
    this.frames = 0;           // frames rendered since load
    new ResizeObserver(() => this.resize()).observe(canvas.parentElement);
  }

  /** Builds the scene for a robot description (hello.robot) and a row layout. */
  configure(robot, layout) {
    for (const id of [...this.figures.keys()]) this.removeRobot(id);
    if (this.desired) {
      this.scene.remove(this.desired.line, this.markers.group, this.magnified);
      this.desired.dispose();
    }
    this.robot = robot;
    this.layout = layout;
    this.geometry = geometry(robot);
    this.desired = new ToolPath(TRACE_POINTS, 0x333333, { dash: [0.004, 0.003] });
    this.scene.add(this.desired.line);
    this.markers = new DisturbanceMarkers(robot.base_radius);
    this.scene.add(this.markers.group);
    this.magnified = new THREE.Mesh(
      new THREE.OctahedronGeometry(0.025 * robot.base_radius), new THREE.MeshBasicMaterial({ color: 0xc62828 }));
    this.magnified.visible = false;
    this.scene.add(this.magnified);
    this.target = new THREE.Vector3(0, 0, 0.5 * (robot.home + robot.stroke[0]) + 0.25 * robot.tool_offset);
    // Radius of a sphere around the robot: arms reach arm_length from P, rails rise to the stroke top.
    this.radius =
      0.42 * Math.hypot(2 * Math.max(robot.base_radius, robot.arm_length), robot.stroke[1] + robot.tool_offset);
    this.ensureRobot(0);
    this.resize();
    this.preset("iso");
  }

  /** Adds the figure of robot `id` if it has none (0 = main, others are translucent ghosts). */
  ensureRobot(id) {
    if (this.figures.has(id)) return;
    const color = robotColor(id);
    const figure = new RobotFigure(this.robot, id === 0 ? { color } : { color, opacity: GHOST_OPACITY, base: false });
    this.figures.set(id, figure);
    this.scene.add(figure.group);
    // a ghost's trace dashed as its plot lines, 1 px there → 1 mm here (the first two lengths)
    const dash = robotDash(id)?.slice(0, 2).map((px) => px * 1e-3);
    const trace = new ToolPath(TRACE_POINTS, color, { opacity: id === 0 ? 1 : 0.7, dash });
    this.traces.set(id, trace);
    this.scene.add(trace.line);
    this.dirty = true;
  }

  removeRobot(id) {
    const f = this.figures.get(id);
    if (!f) return;
    this.scene.remove(f.group, this.traces.get(id).line);
    f.dispose();
    this.traces.get(id).dispose();
    this.figures.delete(id);
    this.traces.delete(id);
    this.dirty = true;
  }

  preset(name) {
    const dirs = { iso: [1, -1.2, 0.9], top: [0, -0.001, 1], side: [0, -1, 0.08] };
    const d = new THREE.Vector3(...(dirs[name] ?? dirs.iso)).normalize();
    // Far enough that the robot fits the narrower of the two fields of view.
    const half = THREE.MathUtils.degToRad(this.camera.fov / 2);
    const fit = Math.min(half, Math.atan(Math.tan(half) * this.camera.aspect));
    this.camera.position.copy(this.target).addScaledVector(d, (1.05 * this.radius) / Math.sin(fit));
    this.controls.target.copy(this.target);
    this.controls.update();
    this.dirty = true;
  }

  /** Turns the camera about the robot: `azimuth` about the vertical, `polar` towards it [rad]. */
  orbit(azimuth, polar) {
    const offset = this.camera.position.clone().sub(this.controls.target);
    const r = offset.length();
    const az = Math.atan2(offset.y, offset.x) + azimuth;
    const pol = THREE.MathUtils.clamp(Math.acos(offset.z / r) + polar, 0.01, Math.PI - 0.01);
    offset.set(r * Math.sin(pol) * Math.cos(az), r * Math.sin(pol) * Math.sin(az), r * Math.cos(pol));
    this.camera.position.copy(this.controls.target).add(offset);
    this.controls.update();
    this.dirty = true;
  }

  /** Moves the camera `factor` times its distance from the robot (< 1: closer). */
  zoom(factor) {
    const offset = this.camera.position.clone().sub(this.controls.target);
    const r = THREE.MathUtils.clamp(offset.length() * factor, 0.2 * this.radius, 20 * this.radius);
    this.camera.position.copy(this.controls.target).addScaledVector(offset.normalize(), r);
    this.controls.update();
    this.dirty = true;
  }

  setExaggeration(k) {
    this.exaggeration = k;
    this.dirty = true;
  }

  setTraceSeconds(s) {
    this.traceSeconds = s;
    this.dirty = true;
  }

  addDisturbanceMarker(at, force) {
    this.markers.add(at, force);
    this.dirty = true;
  }

  clearMarkers() {
    this.markers.clear();
    this.dirty = true;
  }

  /** Poses every robot at `time` from `store` and redraws the paths of the last traceSeconds. */
  update(store, time) {
    if (!this.layout || !Number.isFinite(time)) return;
    const L = this.layout;
    const k = this.exaggeration;
    for (const [id, samples] of store.robots) {
      if (!samples.length) continue;
      this.ensureRobot(id);
      const v = interpolate(samples, L.time, time, [...L.theta, ...L.tool_des, ...L.tool]);
      this.figures.get(id).setPose(forwardKinematics(this.geometry, actuatorPositions(this.geometry, v.slice(0, 3))));
      const from = samples.lowerBound(L.time, time - this.traceSeconds);
      const to = samples.lowerBound(L.time, time + 1e-9);
      const point = (i, cols) => cols.map((c) => samples.value(i, c));
      this.traces.get(id).set(to - from, (i) => exaggerated(point(from + i, L.tool_des), point(from + i, L.tool), k));
      if (id === 0) {
        this.desired.set(to - from, (i) => point(from + i, L.tool_des));
        this.magnified.visible = k > 1;
        this.magnified.position.set(...exaggerated(v.slice(3, 6), v.slice(6, 9), k));
      }
    }
    for (const id of [...this.figures.keys()]) if (!store.robots.has(id)) this.removeRobot(id);
    this.dirty = true;
  }

  resize() {
    const parent = this.canvas.parentElement;
    const w = Math.max(1, parent.clientWidth), h = Math.max(1, parent.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  /** Draws the scene if something changed; returns whether it drew. */
  render() {
    if (!this.dirty) return false;
    this.dirty = false;
    this.renderer.render(this.scene, this.camera);
    this.frames += 1;
    return true;
  }

  /** The canvas-pixel position of a world point, for tests and overlays. */
  project(p) {
    const v = new THREE.Vector3(...p).project(this.camera);
    const r = this.canvas.getBoundingClientRect();
    return [(v.x + 1) / 2 * r.width, (1 - v.y) / 2 * r.height];
  }
}
