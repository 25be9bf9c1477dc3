// Session review: synchronised plots on one time axis (glove angular rate and hand angles against
// UAV velocity, gesture/haptic events marked), top-down and 3D trajectory replay with a time
// slider and play/pause, CSV export, notes and delete.
import { api, ApiError, withToken } from '../api';
import { confirmDialog, el, toast } from '../dom';
import { fmt, fmtDatetime, fmtDuration } from '../format';
import type { Page } from '../page';
import {
  available,
  PLOT_MAX_POINTS,
  PLOT_SERIES,
  reviewColumns,
  seriesUrl,
  trackFrom,
  TRACK_MAX_POINTS,
  TRACK_SERIES,
  type Column,
  type ReviewColumns,
  type Track,
} from '../review_data';
import { eventMarks, indexAt } from '../series';
import type { SeriesResponse, SessionDetail } from '../types';
import { TimePlot } from '../widgets/plot';
import { TopDownView, Trajectory3D } from '../widgets/trajectory';

export class ReviewPage implements Page {
  private root!: HTMLElement;
  private id = 0;
  private plots: TimePlot[] = [];
  private top: TopDownView | null = null;
  private view3d: Trajectory3D | null = null;
  private track: Track = { t_s: [], n: [], e: [], d: [] };
  private tS = 0;
  private durationS = 0;
  private playing = false;
  private lastFrameMs = 0;
  private speed = 1;
  private alive = true;

  mount(root: HTMLElement, params: string[]): void {
    this.root = root;
    this.id = Number(params[0]);
    root.append(el('p', {}, `Loading session ${this.id}…`));
    void this.load();
  }

  unmount(): void {
    this.alive = false;
    this.plots.forEach((p) => p.destroy());
    this.view3d?.dispose();
  }

  private async load(): Promise<void> {
    let s: SessionDetail;
    let plot: SeriesResponse;
    let trk: SeriesResponse;
    try {
      s = await api<SessionDetail>('GET', `/api/sessions/${this.id}`);
      // ask only for the series the session has (an unknown name is a 400)
      const none: SeriesResponse = { t_s: [], series: {} };
      const fetchSeries = (wanted: readonly string[], n: number) => {
        const url = seriesUrl(this.id, available(wanted, s.series_names), n);
        return url ? api<SeriesResponse>('GET', url) : Promise.resolve(none);
      };
      [plot, trk] = await Promise.all([
        fetchSeries(PLOT_SERIES, PLOT_MAX_POINTS),
        fetchSeries(TRACK_SERIES, TRACK_MAX_POINTS),
      ]);
    } catch (e) {
      if (this.alive)
        this.root.replaceChildren(
          el('h2', {}, `Session ${this.id}`),
          el('p', { class: 'form-error' }, `Cannot load it: ${(e as Error).message}`),
          el('a', { href: '#/sessions' }, 'back to the list'),
        );
      return;
    }
    if (!this.alive) return;
    this.track = trackFrom(trk);
    this.durationS = Math.max(s.duration_s ?? 0, this.track.t_s[this.track.t_s.length - 1] ?? 0);
    this.build(s, reviewColumns(plot));
  }

  private build(s: SessionDetail, d: ReviewColumns): void {
    const notes = el('textarea', {
      rows: 3,
      style: 'width:100%',
      'data-testid': 'notes',
    });
    notes.value = s.notes ?? '';
    const slider = el('input', {
      type: 'range',
      min: 0,
      max: this.durationS,
      step: 0.05,
      value: 0,
      'data-testid': 'replay-slider',
    });
    slider.addEventListener('input', () => this.seek(Number(slider.value)));
    const play = el('button', { 'data-testid': 'replay-play', onclick: () => this.togglePlay() }, 'Play');
    const speed = el(
      'select',
      { 'data-testid': 'replay-speed' },
      ...[1, 2, 4, 8].map((v) => el('option', { value: v }, `${v}×`)),
    );
    speed.addEventListener('change', () => (this.speed = Number(speed.value)));
    const summary = el(
      'div',
      { class: 'cells', 'data-testid': 'summary' },
      ...(
        [
          ['started', fmtDatetime(s.started_ms)],
          ['duration', fmtDuration(s.duration_s)],
          ['glove', s.glove_id],
          ['UAV link', s.uav_link],
          ['distance', fmt(s.distance_m, 1, 'm')],
          ['max speed', fmt(s.max_speed_m_s, 2, 'm/s')],
          ['haptic warnings', String(s.haptic_warnings ?? 0)],
          ['gestures', String(s.gestures ?? 0)],
          ['frames lost', String(s.frames_lost ?? 0)],
          ['interrupted', s.interrupted ? 'yes' : 'no'],
        ] as [string, string][]
      ).map(([k, v]) =>
        el('div', { class: 'cell' }, el('span', {}, k), el('span', { class: 'num' }, v ?? '–')),
      ),
    );
    const plotsHost = el('div', { style: 'display:grid;gap:8px;align-content:start' });
    const view3dHost = el('div', { class: 'traj3d', 'data-testid': 'traj3d' });
    this.root.replaceChildren(
      el(
        'div',
        { style: 'display:flex;gap:12px;align-items:center' },
        el('a', { href: '#/sessions' }, '← sessions'),
        el('h2', { 'data-testid': 'review-title' }, `Session ${s.id}${s.live ? ' (recording)' : ''}`),
        el(
          'a',
          {
            href: withToken(`/api/sessions/${s.id}/export.csv`),
            download: `session-${s.id}.csv`,
            'data-testid': 'export-csv',
          },
          'Export CSV',
        ),
        el(
          'button',
          { class: 'danger', 'data-testid': 'delete-session', onclick: () => void this.remove() },
          'Delete…',
        ),
      ),
      el(
        'div',
        { class: 'replay-bar' },
        play,
        speed,
        slider,
        el('span', { class: 'num', 'data-testid': 'replay-time' }, '0.0 s'),
      ),
      el(
        'div',
        { class: 'review' },
        el(
          'div',
          { style: 'display:grid;gap:8px;align-content:start' },
          plotsHost,
          el('section', { class: 'panel' }, el('h3', {}, 'Summary'), summary),
        ),
        el(
          'div',
          { style: 'display:grid;gap:8px;align-content:start' },
          el(
            'section',
            { class: 'panel' },
            el('h3', {}, `Top-down (north up)${s.world?.name ? ` · world ${s.world.name}` : ''}`),
            el('div', { class: 'topdown-host' }),
          ),
          el('section', { class: 'panel' }, el('h3', {}, '3D replay (drag to orbit)'), view3dHost),
          el(
            'section',
            { class: 'panel' },
            el('h3', {}, 'Notes'),
            notes,
            el(
              'button',
              { 'data-testid': 'save-notes', onclick: () => void this.saveNotes(notes.value) },
              'Save notes',
            ),
          ),
        ),
      ),
    );
    const marks = eventMarks(s.events);
    const mk = (
      title: string,
      left: string,
      cols: Column[],
      labels: string[],
      colors: string[],
      scales: ('left' | 'right')[],
    ) => {
      const host = el('div', { class: 'panel', 'data-testid': 'review-plot' });
      plotsHost.append(host);
      const p = new TimePlot(
        host,
        labels.map((label, k) => ({
          label,
          color: colors[k],
          scale: scales[k],
          dash: scales[k] === 'right' ? [8, 4] : undefined,
        })),
        {
          title,
          leftUnit: left,
          rightUnit: 'm/s',
          height: 200,
          syncKey: `session-${s.id}`,
          reportLineBreaks: true,
        },
      );
      p.marks = marks;
      p.setData([d.t, ...cols]);
      this.plots.push(p);
    };
    const blue = '#0b4f9c',
      green = '#2e7d32',
      purple = '#6a1b9a',
      red = '#c62828',
      orange = '#ef6c00';
    mk(
      'Glove angular rate vs UAV velocity',
      '°/s',
      [d.rate_x, d.rate_y, d.rate_z, d.uav_forward, d.uav_right],
      ['ωx °/s', 'ωy °/s', 'ωz °/s', 'UAV fwd m/s', 'UAV right m/s'],
      [blue, green, purple, red, orange],
      ['left', 'left', 'left', 'right', 'right'],
    );
    mk(
      'Hand angles vs UAV velocity',
      '°',
      [d.tilt_forward, d.tilt_right, d.yaw_left, d.uav_forward, d.uav_right],
      ['tilt fwd °', 'tilt right °', 'yaw left °', 'UAV fwd m/s', 'UAV right m/s'],
      [blue, green, purple, red, orange],
      ['left', 'left', 'left', 'right', 'right'],
    );
    mk(
      'Command, speed and haptic level',
      'level',
      [d.haptic_level, d.cmd_forward, d.cmd_right, d.ground_speed],
      ['haptic level', 'cmd fwd m/s', 'cmd right m/s', 'ground speed m/s'],
      [red, blue, green, '#111'],
      ['left', 'right', 'right', 'right'],
    );
    this.top = new TopDownView(this.track, s.world);
    this.root.querySelector('.topdown-host')?.append(this.top.canvas);
    this.view3d = new Trajectory3D(view3dHost, this.track, s.world);
    this.seek(0);
    requestAnimationFrame((t) => this.tick(t));
  }

  private seek(tS: number): void {
    this.tS = Math.max(0, Math.min(this.durationS, tS));
    const i = indexAt(this.track.t_s, this.tS);
    this.top?.draw(i);
    this.view3d?.setIndex(i);
    for (const p of this.plots) {
      p.cursorT = this.tS;
      p.redraw();
    }
    const slider = this.root.querySelector<HTMLInputElement>('[data-testid=replay-slider]');
    if (slider && Number(slider.value) !== this.tS) slider.value = String(this.tS);
    const label = this.root.querySelector('[data-testid=replay-time]');
    if (label) label.textContent = `${this.tS.toFixed(1)} s / ${this.durationS.toFixed(1)} s`;
  }

  private togglePlay(): void {
    this.playing = !this.playing;
    if (this.playing && this.tS >= this.durationS) this.seek(0);
    const b = this.root.querySelector('[data-testid=replay-play]');
    if (b) b.textContent = this.playing ? 'Pause' : 'Play';
  }

  private tick(now: number): void {
    if (!this.alive) return;
    const dt = this.lastFrameMs ? (now - this.lastFrameMs) / 1000 : 0;
    this.lastFrameMs = now;
    if (this.playing) {
      this.seek(this.tS + dt * this.speed);
      if (this.tS >= this.durationS) this.togglePlay();
    }
    requestAnimationFrame((t) => this.tick(t));
  }

  private async saveNotes(notes: string): Promise<void> {
    try {
      await api('PUT', `/api/sessions/${this.id}`, { notes });
      toast('Notes saved');
    } catch (e) {
      toast(`Cannot save the notes: ${e instanceof ApiError ? e.message : String(e)}`, true);
    }
  }

  private async remove(): Promise<void> {
    if (
      !(await confirmDialog(
        `Delete session ${this.id}?`,
        'Its recording is removed from the database for good.',
        'Delete',
      ))
    )
      return;
    try {
      await api('DELETE', `/api/sessions/${this.id}`);
      toast(`Session ${this.id} deleted`);
      location.hash = '#/sessions';
    } catch (e) {
      toast(`Cannot delete: ${e instanceof ApiError ? e.message : String(e)}`, true);
    }
  }
}
