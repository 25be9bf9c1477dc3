// Shapes of the console's JSON API under the names the dashboard uses: aliases over the types
// generated from docs/openapi.json (src/generated/api.ts, `npm run gen:types`, run by build, test
// and lint). The document is the one definition: change a field there, not here.
//
// Where the dashboard reads more loosely than the console writes (a field an older console left
// out, a value the page's own models clear to null, a test fixture with only what it tests), the
// alias says so with Opt/OrNull/Str below. Their keys must be keys of the generated type, so a
// field renamed or dropped in the document fails to compile here too.
import type { components } from './generated/api';

type Schemas = components['schemas'];
/** T with the keys K optional. */
type Opt<T, K extends keyof T> = Omit<T, K> & Partial<Pick<T, K>>;
/** T with the keys K also allowed to be null (optional keys stay optional). */
type OrNull<T, K extends keyof T> = Omit<T, K> & { [P in keyof Pick<T, K>]: Pick<T, K>[P] | null };
/** T with the keys K any string (optional keys stay optional), not only the values the console writes. */
type Str<T, K extends keyof T> = Omit<T, K> & { [P in keyof Pick<T, K>]: string };

export type Vec3 = Schemas['Vec3'];
/** w, x, y, z (scalar first). */
export type QuatArr = Schemas['Quaternion'];

export type StateSnapshot = Schemas['StateSnapshot'];
export type FingerSnapshot = Schemas['FingerStatus'];
export type Alarm = Schemas['Alarm'];
export type FlightPhase = Schemas['UavStatus']['flight_phase'];
export type TakeoffProgress = Schemas['TakeoffProgress'];
export type TakeoffState = TakeoffProgress['state'];
/** A checklist line; the page builds its own lines (detail null) from what it was given. */
export type PreflightItem = Opt<OrNull<Str<Schemas['PreflightItem'], 'id'>, 'detail'>, 'detail'>;
export type PreflightItemState = PreflightItem['state'];
export type Preflight = Omit<Schemas['Preflight'], 'items'> & { items: PreflightItem[] };
/** A STATUSTEXT (snapshot or "autopilot" event); the page names the severity when it has no name. */
export type AutopilotMessage = Opt<Str<Schemas['AutopilotMessage'], 'severity_name'>, 'severity_name'>;

/** The answer of POST /api/uav/... */
export type ActionAnswer = Schemas['ActionAnswer'];

/**
 * A WebSocket event as the page reads it: the envelope, and the kind's fields (WsEvent's
 * *EventFields in the document) looked at one by one, each checked before use.
 */
export type EventMessage = Schemas['EventEnvelope'] & { [field: string]: unknown };
export type ServerMessage = StateSnapshot | EventMessage;

/** A wizard step; `pose` is a drawing key this console does not send (the page then uses the id). */
export type CalibrationStep = OrNull<
  Opt<Str<Schemas['CalibrationStep'], 'id'>, 'required' | 'progress'>,
  'reason' | 'detail'
> & { pose?: string };
export type StepStatus = CalibrationStep['status'];
export type CalibrationInfo = Opt<Omit<Schemas['CalibrationState'], 'steps'>, 'complete' | 'missing'> & {
  steps: CalibrationStep[];
};
export type CalibrationSaved = Schemas['CalibrationSaved'];

export type SessionSummary = Schemas['SessionSummary'];
export type SessionDetail = Schemas['SessionDetail'];
/**
 * A recorded event (RecordedEvent: the WebSocket event without `type`, plus `t_s`), read field by
 * field: a session recorded by another version may carry kinds and fields this one does not know.
 */
export type SessionEvent = Pick<Schemas['RecordedEventEnvelope'], 't_s'> & {
  kind: string;
  [field: string]: unknown;
};

export type Obstacle = Opt<Schemas['BoxObstacle'], 'name'> | Opt<Schemas['CylinderObstacle'], 'name'>;
export type Gate = Opt<Schemas['Gate'], 'name'>;
export type WorldObject = Opt<Schemas['WorldObject'], 'name' | 'grasp_radius_m' | 'height_m'>;
/** The world a session flew in, or what is left of it when its file cannot be read (error, no obstacles). */
export type World = Opt<
  Omit<Schemas['World'], 'obstacles' | 'gates' | 'objects'>,
  'name' | 'bounds_ned_m' | 'start'
> &
  Partial<Pick<Schemas['WorldLoadError'], 'error'>> & {
    obstacles: Obstacle[];
    gates?: Gate[];
    objects?: WorldObject[];
  };
export type SeriesResponse = Opt<Schemas['Series'], 'downsampled'>;

export type ApiErrorBody = Schemas['ErrorBody'];
