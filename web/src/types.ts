// Shapes of the console's JSON API as the dashboard reads them (docs/api.md). Every field the
// page uses is optional-tolerant at the edges: render code checks before use.

export type Vec3 = [number, number, number];
export type QuatArr = [number, number, number, number]; // w, x, y, z (scalar first)

export interface FingerSnapshot {
  present: boolean;
  flex_deg: number;
  closure: number;
}

export interface Alarm {
  code: string;
  message: string;
  since_ms?: number;
}

/** uav.flight_phase: where the vehicle is in its flight (absent from older consoles). */
export type FlightPhase = 'ground' | 'taking_off' | 'flying' | 'landing';

export type TakeoffState = 'none' | 'requested' | 'climbing' | 'complete' | 'failed';

/** uav.takeoff: the last takeoff's progress. */
export interface TakeoffProgress {
  state: TakeoffState;
  target_m?: number | null;
  detail?: string | null; // e.g. "climbing: 1.2 of 2.0 m"
}

export type PreflightItemState = 'ok' | 'fail' | 'unknown' | 'na';

export interface PreflightItem {
  id: string; // glove_fresh, glove_calibrated, reference_set, uav_link, prearm, estimator, home, gps, battery, armed
  label: string;
  state: PreflightItemState;
  detail?: string | null;
}

/** The go/no-go checklist: go when every item is ok or na (unknown does not block). */
export interface Preflight {
  go: boolean;
  items: PreflightItem[];
}

/** A STATUSTEXT from the autopilot (snapshot autopilot_messages, event kind "autopilot"). */
export interface AutopilotMessage {
  t_ms: number; // console time
  severity: number; // MAV_SEVERITY: 0 emergency .. 7 debug
  severity_name?: string;
  text: string;
}

/** The answer of POST /api/uav/... (200 accepted from consoles that wait, 202 requested from older ones). */
export interface ActionAnswer {
  action?: string;
  status?: string; // "accepted" | "requested"
  message?: string;
}

export interface StateSnapshot {
  type: 'state';
  t_ms: number;
  session_id?: number | null;
  glove: {
    id: string;
    connected: boolean;
    stale: boolean;
    last_frame_age_ms: number;
    rate_hz: number;
    loss_pct: number;
    battery_v: number | null;
    frames: number;
    rejected: Record<string, number>;
    other_gloves?: string[];
  };
  hand: {
    reference_set: boolean;
    q: QuatArr;
    q_rel: QuatArr;
    roll_deg: number;
    pitch_deg: number;
    yaw_deg: number;
    tilt_forward_deg: number;
    tilt_right_deg: number;
    yaw_left_deg: number;
    rate_deg_s: Vec3;
    quasi_static: boolean;
    finger_lock: boolean;
    /** The wrist estimate is being re-acquired after a glove gap (hovering); older consoles omit it. */
    reacquiring?: boolean;
    fingers: Record<string, FingerSnapshot>;
  };
  gesture: {
    gripper: string;
    last?: { kind: string; t_ms: number } | null;
    recognising?: string | null;
  };
  command: {
    forward_m_s: number;
    right_m_s: number;
    down_m_s: number;
    yaw_rate_deg_s: number;
    altitude_target_m: number;
    motion_enabled: boolean;
  };
  uav: {
    link: string;
    link_ok: boolean;
    armed: boolean;
    mode: string;
    landed: string;
    altitude_m: number;
    ground_speed_m_s: number;
    pos_ned_m: Vec3;
    vel_ned_m_s: Vec3;
    roll_deg: number;
    pitch_deg: number;
    yaw_deg: number;
    battery_v: number | null;
    battery_pct: number | null;
    gripper_closed: boolean;
    flight_phase?: FlightPhase;
    takeoff?: TakeoffProgress | null;
  };
  haptic: {
    level: number;
    intensity: number;
    pattern: string;
    speed_thresholds_m_s: number[];
  };
  alarms: Alarm[];
  health?: Record<string, unknown>;
  preflight?: Preflight | null; // absent from older consoles
  autopilot_messages?: AutopilotMessage[]; // the last 20, oldest first
}

export interface EventMessage {
  type: 'event';
  kind: string;
  t_ms: number;
  [key: string]: unknown;
}

export type ServerMessage = StateSnapshot | EventMessage;

export type StepStatus = 'pending' | 'running' | 'done' | 'refused';

export interface CalibrationStep {
  id: string;
  title: string;
  instruction: string;
  pose?: string; // drawing key; absent: the step id picks it
  duration_s: number;
  required?: boolean; // false: the step may be skipped (magnetometer)
  status: StepStatus;
  progress?: number;
  quality?: number | null; // once done
  quality_unit?: string; // unit of quality (deg/s, deg, uT)
  reason?: string | null; // refusal reason code (e.g. "moving")
  detail?: string | null; // the sentence for the operator (refusal or result)
}

export interface CalibrationInfo {
  steps: CalibrationStep[];
  complete?: boolean; // every required step done
  missing?: string; // required steps not done, comma separated
}

export interface CalibrationSaved {
  status: string; // "saved"
  operator?: string;
  saved_to?: string;
}

export interface SessionSummary {
  id: number;
  started_ms: number;
  ended_ms: number | null;
  duration_s: number;
  glove_id: string;
  uav_link: string;
  distance_m: number;
  max_speed_m_s: number;
  haptic_warnings: number;
  gestures: number;
  frames_lost: number;
  interrupted: boolean;
  live?: boolean;
  notes: string;
}

export interface Obstacle {
  kind: 'box' | 'cylinder';
  center_ned_m: Vec3;
  size_m?: Vec3;
  radius_m?: number;
  height_m?: number;
  name?: string;
}

export interface Gate {
  name?: string;
  center_ned_m: Vec3;
  heading_deg: number; // passage direction, deg clockwise from north
  width_m: number;
  height_m: number;
}

export interface WorldObject {
  name?: string;
  pos_ned_m: Vec3; // grasp point
  grasp_radius_m?: number;
  height_m?: number;
}

export interface World {
  name?: string;
  error?: string; // the world file could not be read (then obstacles is empty)
  bounds_ned_m?: { min: Vec3; max: Vec3 };
  obstacles: Obstacle[];
  gates?: Gate[];
  objects?: WorldObject[];
  start?: { pos_ned_m: Vec3; heading_deg: number };
}

export interface SessionEvent {
  t_s: number;
  kind: string;
  [key: string]: unknown;
}

export interface SessionDetail extends SessionSummary {
  series_names?: string[];
  events?: SessionEvent[];
  world?: World | null;
}

export interface SeriesResponse {
  t_s: number[];
  series: Record<string, (number | null)[]>;
  downsampled?: boolean;
}

export interface ApiErrorBody {
  error: { code: string; message: string; field?: string };
}
