// Session history: summaries with sorting and filtering; a row opens the review page.
import { api } from '../api';
import { el } from '../dom';
import { fmt, fmtDatetime, fmtDuration } from '../format';
import type { Page } from '../page';
import { filterSessions, sortSessions, type ListFilter, type SortKey } from '../sessions_model';
import type { SessionSummary } from '../types';

const COLUMNS: { key: SortKey; label: string; cell: (s: SessionSummary) => string }[] = [
  { key: 'id', label: '#', cell: (s) => String(s.id) },
  { key: 'started_ms', label: 'started', cell: (s) => fmtDatetime(s.started_ms) },
  {
    key: 'duration_s',
    label: 'duration',
    cell: (s) => (s.live ? `${fmtDuration(s.duration_s)} (live)` : fmtDuration(s.duration_s)),
  },
  { key: 'glove_id', label: 'glove', cell: (s) => s.glove_id ?? '–' },
  { key: 'uav_link', label: 'UAV link', cell: (s) => s.uav_link ?? '–' },
  { key: 'distance_m', label: 'distance', cell: (s) => fmt(s.distance_m, 1, 'm') },
  { key: 'max_speed_m_s', label: 'max speed', cell: (s) => fmt(s.max_speed_m_s, 2, 'm/s') },
  { key: 'haptic_warnings', label: 'haptic warnings', cell: (s) => String(s.haptic_warnings ?? 0) },
  { key: 'gestures', label: 'gestures', cell: (s) => String(s.gestures ?? 0) },
  { key: 'frames_lost', label: 'frames lost', cell: (s) => String(s.frames_lost ?? 0) },
  { key: 'interrupted', label: 'interrupted', cell: (s) => (s.interrupted ? 'yes' : '') },
  { key: 'notes', label: 'notes', cell: (s) => (s.notes ?? '').slice(0, 60) },
];

export class SessionsPage implements Page {
  private root!: HTMLElement;
  private all: SessionSummary[] = [];
  private sortKey: SortKey = 'started_ms';
  private ascending = false;
  private filter: ListFilter = { text: '', onlyWarnings: false, hideInterrupted: false };

  mount(root: HTMLElement): void {
    this.root = root;
    const text = el('input', {
      type: 'search',
      placeholder: 'filter: glove, link, notes, #',
      'data-testid': 'session-filter',
      style: 'width:300px',
    });
    text.addEventListener('input', () => {
      this.filter.text = text.value;
      this.render();
    });
    const warn = el('input', { type: 'checkbox', 'data-testid': 'only-warnings' });
    warn.addEventListener('change', () => {
      this.filter.onlyWarnings = warn.checked;
      this.render();
    });
    const intr = el('input', { type: 'checkbox', 'data-testid': 'hide-interrupted' });
    intr.addEventListener('change', () => {
      this.filter.hideInterrupted = intr.checked;
      this.render();
    });
    root.append(
      el('h2', {}, 'Sessions'),
      el(
        'div',
        { class: 'filters' },
        text,
        el('label', {}, warn, ' with haptic warnings only'),
        el('label', {}, intr, ' hide interrupted'),
        el('button', { onclick: () => void this.load() }, 'Refresh'),
        el('span', { class: 'muted', 'data-testid': 'session-count' }),
      ),
      el('div', { class: 'list-host' }, 'Loading…'),
    );
    void this.load();
  }

  unmount(): void {}

  private async load(): Promise<void> {
    try {
      const res = await api<{ sessions: SessionSummary[] } | SessionSummary[]>('GET', '/api/sessions');
      this.all = Array.isArray(res) ? res : (res?.sessions ?? []);
      this.render();
    } catch (e) {
      this.root
        .querySelector('.list-host')
        ?.replaceChildren(el('p', { class: 'form-error' }, `Cannot load sessions: ${(e as Error).message}`));
    }
  }

  private render(): void {
    const rows = sortSessions(filterSessions(this.all, this.filter), this.sortKey, this.ascending);
    const head = el(
      'tr',
      {},
      ...COLUMNS.map((c) =>
        el(
          'th',
          {
            'data-sort': c.key,
            onclick: () => {
              if (this.sortKey === c.key) this.ascending = !this.ascending;
              else {
                this.sortKey = c.key;
                this.ascending = true;
              }
              this.render();
            },
          },
          c.label + (this.sortKey === c.key ? (this.ascending ? ' ▲' : ' ▼') : ''),
        ),
      ),
    );
    const body = el(
      'tbody',
      {},
      ...rows.map((s) =>
        el(
          'tr',
          {
            'data-session': s.id,
            onclick: () => {
              location.hash = `#/sessions/${s.id}`;
            },
          },
          ...COLUMNS.map((c) => el('td', {}, c.cell(s))),
        ),
      ),
    );
    const count = this.root.querySelector('[data-testid=session-count]');
    if (count) count.textContent = `${rows.length} of ${this.all.length} sessions`;
    this.root
      .querySelector('.list-host')
      ?.replaceChildren(
        rows.length || this.all.length
          ? el('table', { class: 'list', 'data-testid': 'sessions-table' }, el('thead', {}, head), body)
          : el('p', {}, 'No session recorded yet.'),
      );
  }
}
