// The glove panel's authentication cell: a paired glove's id and boot, or the warning that anyone on
// the operator's network can send glove frames (docs/security.md).
import type { StateSnapshot } from './types';

export type GloveAuth = StateSnapshot['glove']['auth'];

export interface AuthCell {
  text: string;
  cls: 'ok' | 'bad';
  title: string;
}

export function authCell(auth: GloveAuth | undefined): AuthCell {
  if (!auth?.required)
    return {
      text: 'NOT AUTHENTICATED',
      cls: 'bad',
      title:
        'Glove frames are not authenticated: anyone on this network can send frames that fly the drone. ' +
        'Pair the glove: g2u glove pair --glove ID, then put the key in its firmware.',
    };
  const boot = auth.boot === null ? '' : ` · boot ${auth.boot}`;
  const refused = auth.refused > 0 ? ` · ${auth.refused} refused` : '';
  return {
    text: `signed (${auth.paired_glove ?? '?'}${boot})${refused}`,
    cls: auth.refused > 0 ? 'bad' : 'ok',
    title: `Only frames signed with the key of glove ${auth.paired_glove ?? '?'} are obeyed.`,
  };
}
