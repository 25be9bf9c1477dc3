// Small DOM helpers: element builder, toast, and a modal confirmation dialog.

type Attrs = Record<string, string | number | boolean | null | undefined | ((ev: Event) => void)>;

export function el<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  attrs: Attrs = {},
  ...children: (Node | string | null | undefined)[]
): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === null || v === undefined || v === false) continue;
    if (typeof v === 'function') e.addEventListener(k.replace(/^on/, ''), v);
    else if (k === 'class') e.className = String(v);
    else if (k === 'text') e.textContent = String(v);
    else e.setAttribute(k, v === true ? '' : String(v));
  }
  for (const c of children) if (c !== null && c !== undefined) e.append(c);
  return e;
}

/** Sets text only when it changed (cheap at 60 Hz). */
export function setText(e: Element | null, text: string): void {
  if (e && e.textContent !== text) e.textContent = text;
}

export function toggleClass(e: Element | null, cls: string, on: boolean): void {
  if (e && e.classList.contains(cls) !== on) e.classList.toggle(cls, on);
}

let toastTimer: ReturnType<typeof setTimeout> | null = null;
export function toast(message: string, error = false): void {
  document.querySelector('.toast')?.remove();
  const t = el(
    'div',
    { class: error ? 'toast error' : 'toast', role: 'status', 'data-testid': 'toast' },
    message,
  );
  document.body.append(t);
  if (toastTimer) clearTimeout(toastTimer);
  toastTimer = setTimeout(() => t.remove(), error ? 6000 : 3000);
}

/** A modal yes/no dialog; resolves true on confirm. */
export function confirmDialog(
  title: string,
  body: string,
  confirmLabel: string,
  danger = true,
): Promise<boolean> {
  return new Promise((resolve) => {
    const dlg = el('dialog', { class: 'confirm', 'data-testid': 'confirm-dialog' });
    const done = (v: boolean) => {
      dlg.close();
      dlg.remove();
      resolve(v);
    };
    const ok = el(
      'button',
      { class: danger ? 'danger' : 'primary', 'data-testid': 'confirm-ok', onclick: () => done(true) },
      confirmLabel,
    );
    const cancel = el('button', { 'data-testid': 'confirm-cancel', onclick: () => done(false) }, 'Cancel');
    dlg.append(el('h2', {}, title), el('p', {}, body), el('div', { class: 'actions' }, cancel, ok));
    dlg.addEventListener('cancel', (ev) => {
      ev.preventDefault();
      done(false);
    });
    document.body.append(dlg);
    dlg.showModal();
    cancel.focus();
  });
}

/** True while the user types in a form control or a dialog is open (shortcuts stay off). */
export function typingOrModal(target: EventTarget | null): boolean {
  if (document.querySelector('dialog[open]')) return true;
  const t = target as HTMLElement | null;
  if (!t || !t.tagName) return false;
  const tag = t.tagName.toLowerCase();
  return tag === 'input' || tag === 'textarea' || tag === 'select' || t.isContentEditable;
}
