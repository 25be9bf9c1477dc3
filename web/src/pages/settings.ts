// Settings: GET/PUT /api/config as a form of thresholds, gains, deadzones and limits. The
// console's schema (GET /api/openapi.json) makes choices selects and numbers number inputs with
// their range, unit and default; changed fields are highlighted before Save, each can be reset to
// its default; the API's validation message is shown beside the field it names.
import { api, ApiError } from '../api';
import {
  checkField,
  defaultText,
  fieldForError,
  fieldHint,
  fieldText,
  fieldUnit,
  flattenConfig,
  isChanged,
  isDefault,
  parseField,
  setPath,
  withSchema,
  type ConfigField,
} from '../config_form';
import { configSchema, type FieldSchema } from '../config_schema';
import { el, toast } from '../dom';
import { labelFromName } from '../format';
import type { Page } from '../page';

type Input = HTMLInputElement | HTMLSelectElement;

export class SettingsPage implements Page {
  private root!: HTMLElement;
  private config: unknown = null;
  private schema = new Map<string, FieldSchema>();
  private fields: ConfigField[] = [];
  private inputs = new Map<string, Input>();
  private alive = true;

  mount(root: HTMLElement): void {
    this.root = root;
    root.append(
      el('h2', {}, 'Settings'),
      el('div', { class: 'settings-host' }, 'Loading the configuration…'),
    );
    void this.load();
  }

  unmount(): void {
    this.alive = false;
  }

  private async load(): Promise<void> {
    try {
      // the schema is a help, not a need: an older console without it gets free-text fields
      const [config, doc] = await Promise.all([
        api('GET', '/api/config'),
        api('GET', '/api/openapi.json').catch(() => null),
      ]);
      if (!this.alive) return; // the operator went to another page meanwhile
      this.config = config;
      this.schema = configSchema(doc);
      this.render();
    } catch (e) {
      if (!this.alive) return;
      this.host().replaceChildren(
        el('p', { class: 'form-error' }, `Cannot load the configuration: ${(e as Error).message}`),
      );
    }
  }

  private host(): HTMLElement {
    return this.root.querySelector('.settings-host') as HTMLElement;
  }

  private render(): void {
    this.fields = withSchema(flattenConfig(this.config), this.schema);
    this.inputs.clear();
    const sections = new Map<string, HTMLElement>();
    const form = el('form', { 'data-testid': 'settings-form', novalidate: true });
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
        el('span', { class: 'changed-count', 'data-testid': 'settings-changed' }, ''),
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
      const input = this.input(f);
      this.inputs.set(f.path, input);
      const unit = fieldUnit(f);
      const def = defaultText(f);
      const reset =
        def === null
          ? null
          : el(
              'button',
              {
                type: 'button',
                class: 'reset-default',
                title: `Reset to the default: ${def === '' ? '(empty)' : def}`,
                'aria-label': `Reset ${f.path} to its default`,
                'data-reset-for': f.path,
                onclick: () => this.resetToDefault(f),
              },
              '↺',
            );
      const hint = fieldHint(f);
      sections
        .get(sec)!
        .append(
          el(
            'div',
            { class: 'field', 'data-field-row': f.path, title: f.schema?.description ?? null },
            el(
              'label',
              { for: f.path },
              labelFromName(f.name),
              unit ? el('span', { class: 'muted' }, ` (${unit})`) : null,
            ),
            el('span', { class: 'field-input' }, input, reset),
            hint ? el('span', { class: 'hint muted' }, hint) : null,
            el('span', { class: 'err', 'data-error-for': f.path }),
          ),
        );
      input.addEventListener(f.kind === 'boolean' || f.kind === 'choice' ? 'change' : 'input', () => {
        // an edit answers the refusal: its mark goes until the next Save
        input.classList.remove('invalid');
        const err = this.root.querySelector(`[data-error-for="${CSS.escape(f.path)}"]`);
        if (err) err.textContent = '';
        this.markChanged();
      });
    }
    this.host().replaceChildren(form);
    this.markChanged();
  }

  /** The input of a field: a select of the choices, a checkbox, a number box with the range, text. */
  private input(f: ConfigField): Input {
    if (f.kind === 'choice') {
      const choices = f.schema?.choices ?? [];
      // a value the schema does not list (a newer console) stays selectable
      const all = choices.includes(String(f.value)) ? choices : [String(f.value), ...choices];
      const sel = el(
        'select',
        { name: f.path, id: f.path, 'data-field': f.path },
        ...all.map((c) => el('option', { value: c }, c)),
      );
      sel.value = String(f.value);
      return sel;
    }
    const s = f.schema;
    const input = el('input', {
      name: f.path,
      id: f.path,
      'data-field': f.path,
      type: f.kind === 'boolean' ? 'checkbox' : f.kind === 'number' && s ? 'number' : 'text',
      min: f.kind === 'number' ? s?.min : undefined,
      max: f.kind === 'number' ? s?.max : undefined,
      step: f.kind === 'number' ? s?.step : undefined,
    });
    if (f.kind === 'boolean') input.checked = Boolean(f.value);
    else input.value = fieldText(f);
    return input;
  }

  private inputText(f: ConfigField): string | boolean {
    const input = this.inputs.get(f.path)!;
    return f.kind === 'boolean' && input instanceof HTMLInputElement ? input.checked : input.value;
  }

  /** Marks the fields whose input differs from the loaded value, and counts them beside Save. */
  private markChanged(): void {
    let n = 0;
    for (const f of this.fields) {
      const r = parseField(f.kind, this.inputText(f));
      // text that does not parse is a change too (Save then says what is wrong)
      const changed = r.ok ? isChanged(f, r.value) : true;
      if (changed) n++;
      const row = this.root.querySelector(`[data-field-row="${CSS.escape(f.path)}"]`);
      row?.classList.toggle('changed', changed);
      const reset = row?.querySelector<HTMLButtonElement>('.reset-default');
      if (reset) reset.disabled = r.ok && isDefault(f, r.value);
    }
    const count = this.root.querySelector('[data-testid=settings-changed]');
    if (count) count.textContent = n ? `${n} changed, not saved` : '';
  }

  private resetToDefault(f: ConfigField): void {
    const d = f.schema?.default;
    const input = this.inputs.get(f.path);
    if (d === undefined || !input) return;
    if (f.kind === 'boolean' && input instanceof HTMLInputElement) input.checked = Boolean(d);
    else input.value = defaultText(f) ?? '';
    this.markChanged();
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
      const r = parseField(f.kind, this.inputText(f));
      // the loaded value is the console's own: only what the operator changed is checked here
      const bad = !r.ok ? (r.message ?? 'invalid') : isChanged(f, r.value) ? checkField(f, r.value) : null;
      if (bad) {
        this.showError(f.path, bad);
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
