// Plays alarm announcements (alarm_announcer.ts): a WebAudio tone, then the words through the Web
// Speech API when the browser has it. Browsers let a page sound only after a user gesture: the
// first click or key anywhere unlocks it. The page title and favicon show the alarm count, so a
// tab in the background still tells.
import { alarmTitle, type Announcement } from './alarm_announcer';

export class AlarmSound {
  private ctx: AudioContext | null = null;
  private unlocked = false;
  onUnlock: () => void = () => {};

  constructor(public enabled: boolean) {
    const unlock = () => {
      this.unlock();
      window.removeEventListener('pointerdown', unlock, true);
      window.removeEventListener('keydown', unlock, true);
    };
    window.addEventListener('pointerdown', unlock, true);
    window.addEventListener('keydown', unlock, true);
  }

  /** Whether an announcement now would be heard: sound on and unlocked by a gesture. */
  canPlay(): boolean {
    return this.enabled && this.unlocked;
  }

  isUnlocked(): boolean {
    return this.unlocked;
  }

  private unlock(): void {
    if (this.unlocked) return;
    this.unlocked = true;
    const audioContext = window.AudioContext;
    if (audioContext) {
      try {
        this.ctx = new audioContext();
        void this.ctx.resume().catch(() => {});
      } catch {
        this.ctx = null;
      }
    }
    this.onUnlock();
  }

  play(items: Announcement[]): void {
    if (!this.canPlay() || !items.length) return;
    this.tone(items.some((i) => i.level === 'alarm') ? 'alarm' : 'warning');
    const synth = window.speechSynthesis;
    if (!synth || typeof SpeechSynthesisUtterance === 'undefined') return;
    for (const it of items) {
      const u = new SpeechSynthesisUtterance(it.speech);
      u.lang = 'en';
      u.rate = 1.05;
      synth.speak(u);
    }
  }

  /** Two short beeps (alarm: high-low, warning: one lower pair). */
  private tone(level: 'alarm' | 'warning'): void {
    const ctx = this.ctx;
    if (!ctx) return;
    const freqs = level === 'alarm' ? [880, 660] : [520, 520];
    const t0 = ctx.currentTime + 0.02;
    freqs.forEach((f, i) => {
      const osc = ctx.createOscillator();
      const gain = ctx.createGain();
      osc.type = 'square';
      osc.frequency.value = f;
      const start = t0 + i * 0.22;
      gain.gain.setValueAtTime(0.0001, start);
      gain.gain.exponentialRampToValueAtTime(0.25, start + 0.02);
      gain.gain.exponentialRampToValueAtTime(0.0001, start + 0.18);
      osc.connect(gain).connect(ctx.destination);
      osc.start(start);
      osc.stop(start + 0.2);
    });
  }
}

/** Title and favicon for an alarm count; redraws only when the count changes. */
export class AlarmTabState {
  private shown = -1;

  update(count: number): void {
    if (count === this.shown) return;
    this.shown = count;
    document.title = alarmTitle(count);
    const href = faviconUrl(count);
    if (!href) return;
    let link = document.querySelector<HTMLLinkElement>('link[rel=icon]');
    if (!link) {
      link = document.createElement('link');
      link.rel = 'icon';
      document.head.append(link);
    }
    link.href = href;
  }
}

/** A 32 px favicon: a red disc with the alarm count (9+ above nine), or a green one without. */
function faviconUrl(count: number): string | null {
  const c = document.createElement('canvas');
  c.width = c.height = 32;
  const g = c.getContext('2d');
  if (!g) return null;
  g.beginPath();
  g.arc(16, 16, 15, 0, 2 * Math.PI);
  g.fillStyle = count > 0 ? '#d50000' : '#1b6e20';
  g.fill();
  g.lineWidth = 2;
  g.strokeStyle = '#000';
  g.stroke();
  g.fillStyle = '#fff';
  g.textAlign = 'center';
  g.textBaseline = 'middle';
  g.font = 'bold 20px sans-serif';
  g.fillText(count > 0 ? (count > 9 ? '9+' : String(count)) : '✓', 16, 17);
  return c.toDataURL('image/png');
}
