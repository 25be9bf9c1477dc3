import { describe, expect, it } from 'vitest';
import { authCell } from './glove_auth';

describe('authCell', () => {
  it('warns while frames are not authenticated', () => {
    const c = authCell({ required: false, paired_glove: null, boot: null, refused: 0 });
    expect(c.text).toBe('NOT AUTHENTICATED');
    expect(c.cls).toBe('bad');
    expect(c.title).toContain('g2u glove pair');
  });
  it('warns when the console sent no auth block at all', () => {
    expect(authCell(undefined).cls).toBe('bad');
  });
  it('names the paired glove and its boot', () => {
    const c = authCell({ required: true, paired_glove: 'G2U-01', boot: 42, refused: 0 });
    expect(c).toMatchObject({ text: 'signed (G2U-01 · boot 42)', cls: 'ok' });
  });
  it('flags refused frames', () => {
    const c = authCell({ required: true, paired_glove: 'G2U-01', boot: null, refused: 3 });
    expect(c).toMatchObject({ text: 'signed (G2U-01) · 3 refused', cls: 'bad' });
  });
});
