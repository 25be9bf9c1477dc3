// Settings: GET/PUT /api/config as a form of thresholds, gains, deadzones and limits; the API's
// validation message is shown beside the field it names.
import { api, ApiError } from '../api';
import {
  fieldForError,
  fieldText,
  flattenConfig,
  parseField,
  setPath,
  type ConfigField,
} from '../config_form';
import { el, toast } from '../dom';
import { labelFromName, unitFromName } from '../format';
import type { Page } from '../page';

export class SettingsPage implements Page {
  private root!: HTMLElement;
  private config: unknown = null;
  private fields: ConfigField[] = [];
  private inputs = new Map<string, HTMLInputElement>();

  mount(root: HTMLElement): void {
    this.root = root;
    root.append(
      el('h2', {}, 'Settings'),
      el('div', { class: 'settings-host' }, 'Loading the configuration…'),
    );
    void this.load();
  }

  unmount(): void {}

  private async load(): Promise<void> {
    try {
      this.config = await api('GET', '/api/config');
      this.render();
    } catch (e) {
      this.host().replaceChildren(
        el('p', { class: 'form-error' }, `Cannot load the configuration: ${(e as Error).message}`),
      );
    }
  }

  private host(): HTMLElement {
    return this.root.querySelector('.settings-host') as HTMLElement;
  }

  private render(): void {
    this.fields = flattenConfig(this.config);
    this.inputs.clear();
    const sections = new Map<string, HTMLElement>();
    const form = el('form', { 'data-testid': 'settings-form' });
    form.addEventListener('submit', (ev) => {
      ev.preventDefault();
      void this.save();
    });
    const grid = el('div', { class: 'settings-grid' });
    form.append(
      el(
        'div',
        { class: 'settings-bar' },
        el('button', { class: 'primary', type: 'submit', 'data-testid': 'settings-save' }, 'Save'),
        el('button', { type: 'button', onclick: () => void this.load() }, 'Reload'),
        el(
          'span',
          { class: 'muted' },
          'The console validates every field; a refused value is marked beside it.',
        ),
        el('div', { class: 'form-error', 'data-testid': 'form-error' }),
      ),
      grid,
    );
    for (const f of this.fields) {
      const sec = f.section || 'general';
      if (!sections.has(sec)) {
        const s = el(
          'fieldset',
          { class: 'panel settings-section' },
          el('legend', { style: 'font-weight:800' }, sec),
        );
        sections.set(sec, s);
        grid.append(s);
      }
      const input = el('input', {
        name: f.path,
        'data-field': f.path,
        type: f.kind === 'boolean' ? 'checkbox' : 'text',
      });
      if (f.kind === 'boolean') input.checked = Boolean(f.value);
      else input.value = fieldText(f);
      this.inputs.set(f.path, input);
      const unit = unitFromName(f.name);
      sections
        .get(sec)!
        .append(
          el(
            'div',
            { class: 'field' },
            el(
              'label',
              { for: f.path },
              labelFromName(f.name),
              unit ? el('span', { class: 'muted' }, ` (${unit})`) : null,
            ),
            input,
            el('span', { class: 'err', 'data-error-for': f.path }),
          ),
        );
    }
    this.host().replaceChildren(form);
  }

  private clearErrors(): void {
    this.root.querySelectorAll('[data-error-for]').forEach((e) => (e.textContent = ''));
    this.inputs.forEach((i) => i.classList.remove('invalid'));
    const top = this.root.querySelector('[data-testid=form-error]');
    if (top) top.textContent = '';
  }

  private showError(path: string | null, message: string): void {
    if (path && this.inputs.has(path)) {
      this.inputs.get(path)!.classList.add('invalid');
      const span = this.root.querySelector(`[data-error-for="${CSS.escape(path)}"]`);
      if (span) span.textContent = message;
      this.inputs.get(path)!.focus();
    } else {
      const top = this.root.querySelector('[data-testid=form-error]');
      if (top) top.textContent = message;
    }
  }

  private async save(): Promise<void> {
    this.clearErrors();
    let next = this.config;
    for (const f of this.fields) {
      const input = this.inputs.get(f.path)!;
      const r = parseField(f.kind, f.kind === 'boolean' ? input.checked : input.value);
      if (!r.ok) {
        this.showError(f.path, r.message ?? 'invalid');
        return;
      }
      next = setPath(next, f.path, r.value);
    }
    try {
      const saved = await api('PUT', '/api/config', next);
      this.config = saved && typeof saved === 'object' && !('ok' in saved) ? saved : next;
      this.render();
      toast('Settings saved');
    } catch (e) {
      if (e instanceof ApiError) {
        const path = fieldForError(
          e.field,
          this.fields.map((f) => f.path),
        );
        this.showError(path, e.field && !path ? `${e.field}: ${e.message}` : e.message);
      } else {
        this.showError(null, String(e));
      }
    }
  }
}
