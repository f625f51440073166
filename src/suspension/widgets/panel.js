// The browser side of the book's live panels (suspension.widgets): generic numerics and drawing.
//
// Everything physical arrives as data from Python: the vehicle's matrices and their derivatives
// in the design parameters (suspension.vehicle.affine_description), the road's complex
// harmonics, the weighting filter's analog sections, the comfort scale. This module only forms
// X(p) = X0 + sum_j (p_j - p0_j) dX_j, solves small complex linear systems per frequency, sums
// harmonics (Parseval RMS, time histories) and solves small eigenproblems (symmetric: the
// undamped natural frequencies; general real, by Hessenberg + shifted QR: the damping ratios
// from the state matrix). uPlot (vendored, pinned in package-lock.json) is prepended to this
// file by Python as `uPlot`.

const TWO_PI = 2 * Math.PI;

// ---------------------------------------------------------------------------------------------
// Numerics (exported for the tests)

/** The matrices of the design `values` (one number per parameter of `vehicle`). */
export function formMatrices(vehicle, values) {
  const out = {};
  for (const key of ["M", "C", "K", "F", "S0", "S1", "S2", "D"]) {
    const base = vehicle[key];
    const derivatives = vehicle["d" + key];
    out[key] = base.map((row, i) =>
      row.map((x0, j) => {
        let x = x0;
        for (let p = 0; p < values.length; p++) {
          const change = values[p] - vehicle.values[p];
          if (change !== 0) x += change * derivatives[p][i][j];
        }
        return x;
      }),
    );
  }
  return out;
}

/** Solve the complex n x n system (Are + j Aim) x = b in place (partial pivoting); x in b. */
export function solveComplex(Are, Aim, bre, bim, n) {
  for (let k = 0; k < n; k++) {
    let pivot = k;
    let best = -1;
    for (let i = k; i < n; i++) {
      const size = Math.hypot(Are[i * n + k], Aim[i * n + k]);
      if (size > best) {
        best = size;
        pivot = i;
      }
    }
    if (pivot !== k) {
      for (let j = 0; j < n; j++) {
        let t = Are[k * n + j];
        Are[k * n + j] = Are[pivot * n + j];
        Are[pivot * n + j] = t;
        t = Aim[k * n + j];
        Aim[k * n + j] = Aim[pivot * n + j];
        Aim[pivot * n + j] = t;
      }
      let t = bre[k];
      bre[k] = bre[pivot];
      bre[pivot] = t;
      t = bim[k];
      bim[k] = bim[pivot];
      bim[pivot] = t;
    }
    const pr = Are[k * n + k];
    const pi = Aim[k * n + k];
    const norm = pr * pr + pi * pi;
    for (let i = k + 1; i < n; i++) {
      const ar = Are[i * n + k];
      const ai = Aim[i * n + k];
      if (ar === 0 && ai === 0) continue;
      const fr = (ar * pr + ai * pi) / norm; // factor = a_ik / a_kk
      const fi = (ai * pr - ar * pi) / norm;
      for (let j = k; j < n; j++) {
        const kr = Are[k * n + j];
        const ki = Aim[k * n + j];
        Are[i * n + j] -= fr * kr - fi * ki;
        Aim[i * n + j] -= fr * ki + fi * kr;
      }
      const br = bre[k];
      const bi = bim[k];
      bre[i] -= fr * br - fi * bi;
      bim[i] -= fr * bi + fi * br;
    }
  }
  for (let k = n - 1; k >= 0; k--) {
    let sr = bre[k];
    let si = bim[k];
    for (let j = k + 1; j < n; j++) {
      const ar = Are[k * n + j];
      const ai = Aim[k * n + j];
      sr -= ar * bre[j] - ai * bim[j];
      si -= ar * bim[j] + ai * bre[j];
    }
    const pr = Are[k * n + k];
    const pi = Aim[k * n + k];
    const norm = pr * pr + pi * pi;
    bre[k] = (sr * pr + si * pi) / norm;
    bim[k] = (si * pr - sr * pi) / norm;
  }
}

/**
 * Complex response of the outputs `rows` (indices into the vehicle's outputs) to a unit road
 * height at the front tyre, at `frequencies` (Hz); input i is delayed by offsets[i] / velocity.
 * Returns {re: [Float64Array per row], im: [...]}.
 */
export function frequencyResponse(matrices, offsets, velocity, frequencies, rows) {
  const { M, C, K, F, S0, S1, S2, D } = matrices;
  const n = M.length;
  const m = F[0].length;
  const H = frequencies.length;
  const re = rows.map(() => new Float64Array(H));
  const im = rows.map(() => new Float64Array(H));
  const Are = new Float64Array(n * n);
  const Aim = new Float64Array(n * n);
  const zr = new Float64Array(n);
  const zi = new Float64Array(n);
  const qr = new Float64Array(m);
  const qi = new Float64Array(m);
  for (let h = 0; h < H; h++) {
    const w = TWO_PI * frequencies[h];
    const w2 = w * w;
    for (let i = 0; i < m; i++) {
      const phase = offsets[i] === 0 ? 0 : (-w * offsets[i]) / velocity;
      qr[i] = Math.cos(phase);
      qi[i] = Math.sin(phase);
    }
    for (let i = 0; i < n; i++) {
      for (let j = 0; j < n; j++) {
        Are[i * n + j] = K[i][j] - w2 * M[i][j];
        Aim[i * n + j] = w * C[i][j];
      }
      let fr = 0;
      let fi = 0;
      for (let k = 0; k < m; k++) {
        fr += F[i][k] * qr[k];
        fi += F[i][k] * qi[k];
      }
      zr[i] = fr;
      zi[i] = fi;
    }
    solveComplex(Are, Aim, zr, zi, n);
    rows.forEach((row, r) => {
      let yr = 0;
      let yi = 0;
      for (let k = 0; k < m; k++) {
        yr += D[row][k] * qr[k];
        yi += D[row][k] * qi[k];
      }
      for (let j = 0; j < n; j++) {
        const gr = S0[row][j] - w2 * S2[row][j];
        const gi = w * S1[row][j];
        yr += gr * zr[j] - gi * zi[j];
        yi += gr * zi[j] + gi * zr[j];
      }
      re[r][h] = yr;
      im[r][h] = yi;
    });
  }
  return { re, im };
}

/** Complex gain of a cascade of analog sections [[num, den], ...] (polynomials in s, rad/s). */
export function sectionsGain(sections, frequencies) {
  const H = frequencies.length;
  const re = new Float64Array(H).fill(1);
  const im = new Float64Array(H);
  const polyval = (coefficients, sr, si) => {
    let vr = 0;
    let vi = 0;
    for (const c of coefficients) {
      const t = vr * sr - vi * si + c;
      vi = vr * si + vi * sr;
      vr = t;
    }
    return [vr, vi];
  };
  for (let h = 0; h < H; h++) {
    const si = TWO_PI * frequencies[h];
    for (const [num, den] of sections) {
      const [nr, ni] = polyval(num, 0, si);
      const [dr, di] = polyval(den, 0, si);
      const norm = dr * dr + di * di;
      const gr = (nr * dr + ni * di) / norm;
      const gi = (ni * dr - nr * di) / norm;
      const t = re[h] * gr - im[h] * gi;
      im[h] = re[h] * gi + im[h] * gr;
      re[h] = t;
    }
  }
  return { re, im };
}

/** Steady-state RMS by Parseval: sqrt(sum_i |Y_i a_i|^2 / 2). */
export function parsevalRms(yre, yim, are, aim) {
  let sum = 0;
  for (let i = 0; i < yre.length; i++) {
    const cr = yre[i] * are[i] - yim[i] * aim[i];
    const ci = yre[i] * aim[i] + yim[i] * are[i];
    sum += cr * cr + ci * ci;
  }
  return Math.sqrt(sum / 2);
}

/**
 * Steady-state time histories y_r(t_k) = Re sum_i Y_ri a_i exp(j w_i t_k) on the uniform grid
 * t_k = t0 + k dt (k < count), for every output r at once. Each harmonic's exp(j w dt) rotation
 * is applied by complex multiplication, re-anchored with cos/sin every 64 samples.
 */
export function synthesize(responses, are, aim, omega, t0, dt, count) {
  const R = responses.re.length;
  const out = Array.from({ length: R }, () => new Float64Array(count));
  const cr = new Float64Array(R);
  const ci = new Float64Array(R);
  for (let i = 0; i < omega.length; i++) {
    for (let r = 0; r < R; r++) {
      const yr = responses.re[r][i];
      const yi = responses.im[r][i];
      cr[r] = yr * are[i] - yi * aim[i];
      ci[r] = yr * aim[i] + yi * are[i];
    }
    const stepR = Math.cos(omega[i] * dt);
    const stepI = Math.sin(omega[i] * dt);
    let er = 0;
    let ei = 0;
    for (let k = 0; k < count; k++) {
      if (k % 64 === 0) {
        const phase = omega[i] * (t0 + k * dt);
        er = Math.cos(phase);
        ei = Math.sin(phase);
      }
      for (let r = 0; r < R; r++) out[r][k] += cr[r] * er - ci[r] * ei;
      const t = er * stepR - ei * stepI;
      ei = er * stepI + ei * stepR;
      er = t;
    }
  }
  return out;
}

/** RMS of the samples of y from index `start` on. */
export function sampleRms(y, start = 0) {
  let sum = 0;
  for (let k = start; k < y.length; k++) sum += y[k] * y[k];
  return Math.sqrt(sum / (y.length - start));
}

/** Eigenvalues of the symmetric matrix A (array of rows), ascending, by cyclic Jacobi. */
export function symmetricEigenvalues(A) {
  const n = A.length;
  const a = A.map((row) => row.slice());
  for (let sweep = 0; sweep < 100; sweep++) {
    let off = 0;
    let diagonal = 0;
    for (let i = 0; i < n; i++) {
      diagonal += a[i][i] * a[i][i];
      for (let j = i + 1; j < n; j++) off += a[i][j] * a[i][j];
    }
    if (off <= 1e-32 * diagonal) break;
    for (let p = 0; p < n; p++) {
      for (let q = p + 1; q < n; q++) {
        if (a[p][q] === 0) continue;
        const theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const s = t * c;
        for (let k = 0; k < n; k++) {
          const akp = a[k][p];
          const akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (let k = 0; k < n; k++) {
          const apk = a[p][k];
          const aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
      }
    }
  }
  return a.map((row, i) => row[i]).sort((x, y) => x - y);
}

/** Undamped natural frequencies (Hz) of K v = w^2 M v, M symmetric positive definite. */
export function naturalFrequencies(M, K) {
  const n = M.length;
  const L = M.map((row) => row.map(() => 0)); // Cholesky factor, M = L L^T
  for (let i = 0; i < n; i++) {
    for (let j = 0; j <= i; j++) {
      let s = M[i][j];
      for (let k = 0; k < j; k++) s -= L[i][k] * L[j][k];
      L[i][j] = i === j ? Math.sqrt(s) : s / L[j][j];
    }
  }
  const solveLower = (b) => {
    const x = b.slice();
    for (let i = 0; i < n; i++) {
      for (let k = 0; k < i; k++) x[i] -= L[i][k] * x[k];
      x[i] /= L[i][i];
    }
    return x;
  };
  // A = L^-1 K L^-T: columns of L^-1 K, then the same from the right (A is symmetric).
  const X = K.map((row) => row.slice());
  const columns = [];
  for (let j = 0; j < n; j++) columns.push(solveLower(X.map((row) => row[j])));
  const B = Array.from({ length: n }, (_, i) => columns.map((column) => column[i])); // L^-1 K
  const A = B.map((row) => solveLower(row)); // rows of (L^-1 (L^-1 K)^T)^T = L^-1 K L^-T
  return symmetricEigenvalues(A).map((lambda) => Math.sqrt(Math.max(lambda, 0)) / TWO_PI);
}

/**
 * Balance the real n x n matrix a (array of rows, in place) by powers of 2 (EISPACK balanc):
 * a diagonal similarity that makes row and column norms comparable; eigenvalues unchanged.
 */
function balance(a) {
  const n = a.length;
  const RADIX = 2;
  let done = false;
  while (!done) {
    done = true;
    for (let i = 0; i < n; i++) {
      let r = 0;
      let c = 0;
      for (let j = 0; j < n; j++) {
        if (j !== i) {
          c += Math.abs(a[j][i]);
          r += Math.abs(a[i][j]);
        }
      }
      if (c !== 0 && r !== 0) {
        let g = r / RADIX;
        let f = 1;
        const s = c + r;
        while (c < g) {
          f *= RADIX;
          c *= RADIX * RADIX;
        }
        g = r * RADIX;
        while (c > g) {
          f /= RADIX;
          c /= RADIX * RADIX;
        }
        if ((c + r) / f < 0.95 * s) {
          done = false;
          for (let j = 0; j < n; j++) a[i][j] /= f;
          for (let j = 0; j < n; j++) a[j][i] *= f;
        }
      }
    }
  }
}

/** Reduce a (array of rows, in place) to upper Hessenberg form by Householder reflections. */
function hessenberg(a) {
  const n = a.length;
  const v = new Float64Array(n);
  for (let k = 0; k < n - 2; k++) {
    let scale = 0;
    for (let i = k + 1; i < n; i++) scale += Math.abs(a[i][k]);
    if (scale === 0) continue;
    let h = 0;
    for (let i = k + 1; i < n; i++) {
      v[i] = a[i][k] / scale;
      h += v[i] * v[i];
    }
    const g = v[k + 1] > 0 ? -Math.sqrt(h) : Math.sqrt(h);
    h -= v[k + 1] * g; // v^T v / 2 of v = x - g e1
    v[k + 1] -= g;
    // a <- P a P with P = I - v v^T / h
    for (let j = 0; j < n; j++) {
      let f = 0;
      for (let i = k + 1; i < n; i++) f += v[i] * a[i][j];
      f /= h;
      for (let i = k + 1; i < n; i++) a[i][j] -= f * v[i];
    }
    for (let i = 0; i < n; i++) {
      let f = 0;
      for (let j = k + 1; j < n; j++) f += a[i][j] * v[j];
      f /= h;
      for (let j = k + 1; j < n; j++) a[i][j] -= f * v[j];
    }
    a[k + 1][k] = scale * g;
    for (let i = k + 2; i < n; i++) a[i][k] = 0;
  }
}

/**
 * Eigenvalues of the upper Hessenberg matrix a (array of rows, destroyed) by the Francis
 * double-shift QR iteration (EISPACK hqr). Returns {re, im}; a complex pair is stored as
 * (x + j y, x - j y), a real eigenvalue has im exactly 0.
 */
function hessenbergEigenvalues(a) {
  const n = a.length;
  const re = new Float64Array(n);
  const im = new Float64Array(n);
  let anorm = 0;
  for (let i = 0; i < n; i++) {
    for (let j = Math.max(i - 1, 0); j < n; j++) anorm += Math.abs(a[i][j]);
  }
  let nn = n - 1;
  let t = 0;
  let p = 0;
  let q = 0;
  let r = 0;
  let x;
  let y;
  let z;
  let w;
  while (nn >= 0) {
    let its = 0;
    let l;
    do {
      for (l = nn; l >= 1; l--) {
        const s = Math.abs(a[l - 1][l - 1]) + Math.abs(a[l][l]);
        if (Math.abs(a[l][l - 1]) <= Number.EPSILON * (s === 0 ? anorm : s)) {
          a[l][l - 1] = 0;
          break;
        }
      }
      x = a[nn][nn];
      if (l === nn) {
        re[nn] = x + t; // one real root
        im[nn] = 0;
        nn -= 1;
      } else {
        y = a[nn - 1][nn - 1];
        w = a[nn][nn - 1] * a[nn - 1][nn];
        if (l === nn - 1) {
          // a 2 x 2 block: two roots
          p = 0.5 * (y - x);
          q = p * p + w;
          z = Math.sqrt(Math.abs(q));
          x += t;
          if (q >= 0) {
            z = p + (p >= 0 ? Math.abs(z) : -Math.abs(z));
            re[nn - 1] = x + z;
            re[nn] = z !== 0 ? x - w / z : x + z;
            im[nn - 1] = 0;
            im[nn] = 0;
          } else {
            re[nn - 1] = x + p;
            re[nn] = x + p;
            im[nn - 1] = z;
            im[nn] = -z;
          }
          nn -= 2;
        } else {
          if (its === 60) throw new Error("eigenvalues: the QR iteration did not converge");
          if (its === 10 || its === 20) {
            // an exceptional shift
            t += x;
            for (let i = 0; i <= nn; i++) a[i][i] -= x;
            const s = Math.abs(a[nn][nn - 1]) + Math.abs(a[nn - 1][nn - 2]);
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
          }
          its += 1;
          let m;
          for (m = nn - 2; m >= l; m--) {
            z = a[m][m];
            r = x - z;
            const s0 = y - z;
            p = (r * s0 - w) / a[m + 1][m] + a[m][m + 1];
            q = a[m + 1][m + 1] - z - r - s0;
            r = a[m + 2][m + 1];
            const s = Math.abs(p) + Math.abs(q) + Math.abs(r);
            p /= s;
            q /= s;
            r /= s;
            if (m === l) break;
            const u = Math.abs(a[m][m - 1]) * (Math.abs(q) + Math.abs(r));
            const v = Math.abs(p) * (Math.abs(a[m - 1][m - 1]) + Math.abs(z)
              + Math.abs(a[m + 1][m + 1]));
            if (u <= Number.EPSILON * v) break;
          }
          for (let i = m + 2; i <= nn; i++) {
            a[i][i - 2] = 0;
            if (i !== m + 2) a[i][i - 3] = 0;
          }
          for (let k = m; k <= nn - 1; k++) {
            if (k !== m) {
              p = a[k][k - 1];
              q = a[k + 1][k - 1];
              r = k !== nn - 1 ? a[k + 2][k - 1] : 0;
              x = Math.abs(p) + Math.abs(q) + Math.abs(r);
              if (x !== 0) {
                p /= x;
                q /= x;
                r /= x;
              }
            }
            const s = (p >= 0 ? 1 : -1) * Math.sqrt(p * p + q * q + r * r);
            if (s !== 0) {
              if (k === m) {
                if (l !== m) a[k][k - 1] = -a[k][k - 1];
              } else {
                a[k][k - 1] = -s * x;
              }
              p += s;
              x = p / s;
              y = q / s;
              z = r / s;
              q /= p;
              r /= p;
              for (let j = k; j <= nn; j++) {
                p = a[k][j] + q * a[k + 1][j];
                if (k !== nn - 1) {
                  p += r * a[k + 2][j];
                  a[k + 2][j] -= p * z;
                }
                a[k + 1][j] -= p * y;
                a[k][j] -= p * x;
              }
              const mmin = nn < k + 3 ? nn : k + 3;
              for (let i = l; i <= mmin; i++) {
                p = x * a[i][k] + y * a[i][k + 1];
                if (k !== nn - 1) {
                  p += z * a[i][k + 2];
                  a[i][k + 2] -= p * r;
                }
                a[i][k + 1] -= p * q;
                a[i][k] -= p;
              }
            }
          }
        }
      }
    } while (l < nn - 1);
  }
  return { re, im };
}

/**
 * Eigenvalues of the real n x n matrix A (array of rows; small n): balancing, Householder
 * reduction to Hessenberg form and the shifted QR iteration. Returns {re, im} (unordered).
 */
export function eigenvalues(A) {
  const a = A.map((row) => Array.from(row));
  balance(a);
  hessenberg(a);
  return hessenbergEigenvalues(a);
}

/** Solve M X = B for X (M n x n, B n x m; arrays of rows) by Gaussian elimination. */
function solveReal(M, B) {
  const n = M.length;
  const a = M.map((row) => row.slice());
  const x = B.map((row) => row.slice());
  for (let k = 0; k < n; k++) {
    let pivot = k;
    for (let i = k + 1; i < n; i++) if (Math.abs(a[i][k]) > Math.abs(a[pivot][k])) pivot = i;
    [a[k], a[pivot]] = [a[pivot], a[k]];
    [x[k], x[pivot]] = [x[pivot], x[k]];
    for (let i = k + 1; i < n; i++) {
      const f = a[i][k] / a[k][k];
      if (f === 0) continue;
      for (let j = k; j < n; j++) a[i][j] -= f * a[k][j];
      for (let j = 0; j < x[i].length; j++) x[i][j] -= f * x[k][j];
    }
  }
  for (let k = n - 1; k >= 0; k--) {
    for (let j = 0; j < x[k].length; j++) {
      let s = x[k][j];
      for (let i = k + 1; i < n; i++) s -= a[k][i] * x[i][j];
      x[k][j] = s / a[k][k];
    }
  }
  return x;
}

/** The first-order state matrix A = [[0, I], [-M^-1 K, -M^-1 C]] of M z'' + C z' + K z = 0. */
export function stateMatrix(M, C, K) {
  const n = M.length;
  const stiffness = solveReal(M, K);
  const damping = solveReal(M, C);
  return Array.from({ length: 2 * n }, (_, i) =>
    Array.from({ length: 2 * n }, (_, j) => {
      if (i < n) return j === n + i ? 1 : 0;
      return j < n ? -stiffness[i - n][j] : -damping[i - n][j - n];
    }),
  );
}

/**
 * Damped modes of M z'' + C z' + K z = 0 from the eigenvalues s of its state matrix: each complex
 * pair is one mode with omega_n = |s| and zeta = -Re s / |s|; each real eigenvalue (an
 * overdamped mode gives two) counts as its own mode with zeta = 1. Ascending in omega_n.
 * Returns {frequencies (Hz), ratios}.
 */
export function dampedModes(M, C, K) {
  const { re, im } = eigenvalues(stateMatrix(M, C, K));
  const poles = [];
  for (let i = 0; i < re.length; i++) if (im[i] >= 0) poles.push([re[i], im[i]]);
  const modes = poles.map(([x, y]) => [Math.hypot(x, y), x]).sort((u, v) => u[0] - v[0]);
  return {
    frequencies: modes.map(([omega]) => omega / TWO_PI),
    ratios: modes.map(([omega, x]) => -x / omega),
  };
}

/** The bands of a comfort scale [[low, high|null, label], ...] that contain value. */
export function comfortBands(scale, value) {
  return scale.filter(([low, high]) => low <= value && (high === null || value < high));
}

// ---------------------------------------------------------------------------------------------
// What a panel computes from its spec and the current design

const COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"];
const REFERENCE = "#b3b3b3"; // matplotlib's "0.7"

/** The value of a spec entry that may name a control: {control: name} or a plain value. */
function resolve(entry, design) {
  return entry !== null && typeof entry === "object" && "control" in entry
    ? design[entry.control]
    : entry;
}

/** Parameter values of the vehicle for a design: tables indexed by a control, then controls. */
export function parameterValues(spec, design) {
  const vehicle = spec.vehicle;
  const values = vehicle.values.slice();
  for (const [control, table] of Object.entries(spec.tables || {})) {
    const row = design[control];
    vehicle.parameters.forEach((name, p) => {
      if (name in table) values[p] = table[name][row];
    });
  }
  vehicle.parameters.forEach((name, p) => {
    if (name in design) values[p] = design[name];
  });
  return values;
}

function roadOf(spec, view, design) {
  const road = spec.roads[resolve(view.road, design)];
  const velocity = resolve(view.velocity, design);
  const frequencies = road.wavenumbers.map((n) => n * velocity);
  return { road, velocity, frequencies, omega: frequencies.map((f) => TWO_PI * f) };
}

function outputResponses(spec, matrices, velocity, frequencies, outputs) {
  const names = spec.vehicle.outputs;
  const bases = outputs.map((o) => o.base || o.name);
  const rows = bases.map((name) => names.indexOf(name));
  const response = frequencyResponse(matrices, spec.vehicle.input_offsets, velocity,
    frequencies, rows);
  outputs.forEach((o, r) => {
    if (!o.weighting) return;
    const gain = sectionsGain(spec.weightings[o.weighting], frequencies);
    const re = response.re[r];
    const im = response.im[r];
    for (let h = 0; h < re.length; h++) {
      const t = re[h] * gain.re[h] - im[h] * gain.im[h];
      im[h] = re[h] * gain.im[h] + im[h] * gain.re[h];
      re[h] = t;
    }
  });
  return response;
}

const COMPUTE = {
  modes(spec, view, design, matrices) {
    const result = { frequencies: naturalFrequencies(matrices.M, matrices.K) };
    if (view.damping) result.damping = dampedModes(matrices.M, matrices.C, matrices.K).ratios;
    return result;
  },
  response(spec, view, design, matrices) {
    const velocity = resolve(view.velocity, design);
    const response = outputResponses(spec, matrices, velocity, view.frequencies, view.outputs);
    return { magnitude: response.re.map((re, r) => re.map((x, h) => Math.hypot(x, response.im[r][h]))) };
  },
  history(spec, view, design, matrices) {
    const { road, velocity, frequencies, omega } = roadOf(spec, view, design);
    const response = outputResponses(spec, matrices, velocity, frequencies, view.outputs);
    const [t0, dt, count] = view.time;
    const histories = synthesize(response, road.re, road.im, omega, t0, dt, count);
    const windowStart = Math.round((view.window - t0) / dt);
    return {
      histories,
      window: histories.map((y) => sampleRms(y, windowStart)),
      steady: response.re.map((re, r) => parsevalRms(re, response.im[r], road.re, road.im)),
    };
  },
  rms(spec, view, design, matrices) {
    const { road, velocity, frequencies } = roadOf(spec, view, design);
    const response = outputResponses(spec, matrices, velocity, frequencies, view.outputs);
    const steady = response.re.map((re, r) => parsevalRms(re, response.im[r], road.re, road.im));
    const comfort = view.comfort
      ? comfortBands(spec.comfort_scale, steady[view.outputs.findIndex((o) => o.name === view.comfort)])
      : null;
    return { steady, comfort: comfort && comfort.map((band) => band[2]) };
  },
  front(spec, view, design) {
    return { selected: design[view.control] };
  },
  front3d(spec, view, design) {
    return { selected: design[view.control] };
  },
  profile(spec, view, design) {
    const road = spec.roads[resolve(view.road, design)];
    const factor = view.scale[design[view.scale_control]];
    const velocity = resolve(view.velocity, design);
    const re = road.re.map((a) => a * factor);
    const im = road.im.map((a) => a * factor);
    const omega = road.wavenumbers.map((n) => TWO_PI * n);
    const unit = { re: [new Float64Array(omega.length).fill(1)], im: [new Float64Array(omega.length)] };
    const [x0, dx, count] = view.distance;
    const ones = new Float64Array(omega.length).fill(1);
    const zeros = new Float64Array(omega.length);
    return {
      height: synthesize(unit, re, im, omega, x0, dx, count)[0],
      rms: parsevalRms(ones, zeros, re, im),
      harmonics: omega.length,
      band: [Math.min(...road.wavenumbers) * velocity, Math.max(...road.wavenumbers) * velocity],
      velocity,
    };
  },
  lookup(spec, view, design) {
    let index = 0;
    if (view.control !== null) {
      const value = design[view.control];
      const distances = view.positions.map((p) => Math.abs(p - value));
      index = distances.indexOf(Math.min(...distances));
      const span = view.positions[view.positions.length - 1] - view.positions[0] || 1;
      if (distances[index] > 1e-9 * span) {
        throw new Error(`${view.control} = ${value} was not precomputed`);
      }
    }
    return { index, y: view.series[index], readout: view.readouts[index] };
  },
  design(spec, view, design, matrices, values) {
    return { values: view.parameters.map((p) => values[spec.vehicle.parameters.indexOf(p.name)]) };
  },
};

/** Everything the panel shows for a design: {values, matrices, views: [result per view]}. */
export function computePanel(spec, design) {
  const values = spec.vehicle ? parameterValues(spec, design) : [];
  const matrices = spec.vehicle ? formMatrices(spec.vehicle, values) : null;
  const views = spec.views.map((view) =>
    COMPUTE[view.type](spec, view, design, matrices, values));
  return { values, views };
}

// ---------------------------------------------------------------------------------------------
// Drawing

const FONT = '12px "DejaVu Sans", "Bitstream Vera Sans", Arial, sans-serif';

function format(value, digits) {
  if (!Number.isFinite(value)) return String(value);
  return value.toFixed(digits);
}

/** A number as text, its full-precision SI value in data-value (for the tests). */
function number(value, digits, key, scale = 1) {
  const span = document.createElement("span");
  span.className = "suspension-number";
  span.dataset.key = key;
  span.dataset.value = String(value);
  span.textContent = format(value * scale, digits);
  return span;
}

function axis(label, log, vertical = true) {
  return {
    label,
    font: FONT,
    labelFont: FONT,
    stroke: "#000",
    grid: { stroke: "rgba(0,0,0,0.12)", width: 1 },
    ticks: { stroke: "#000", width: 1, size: 4 },
    space: vertical ? (log ? 30 : 24) : 60,
    size: vertical ? 60 : 30,
    labelSize: 18,
    labelGap: 2,
    // linear axes: enough significant figures for small steps (uPlot's default rounds them)
    ...(log ? {} : { values: (u, splits) => splits.map((v) => (v == null ? "" : String(+v.toPrecision(6)))) }),
  };
}

function makeChart(parent, { title, xlabel, ylabel, logx, logy, series, width, height, registry,
  legend = true }) {
  const options = {
    title,
    width,
    height,
    scales: {
      x: { time: false, distr: logx ? 3 : 1 },
      y: { distr: logy ? 3 : 1, ...(logy ? {} : { auto: true }) },
    },
    axes: [axis(xlabel, logx, false), axis(ylabel, logy)],
    legend: { show: legend && series.length > 1, live: false },
    cursor: { drag: { x: false, y: false }, points: { show: false } },
    series: [{ label: xlabel }, ...series],
  };
  const placeholder = [new Float64Array([1, 2]), ...series.map(() => new Float64Array([1, 1]))];
  const chart = new uPlot(options, placeholder, parent);
  registry.push(chart);
  return chart;
}

function chartWidth(el) {
  return Math.max(360, Math.min(760, (el.clientWidth || 720) - 16));
}

/** The DOM and charts of one view; returns update(result, reference). */
const DRAW = {
  modes(el, spec, view) {
    const p = document.createElement("p");
    p.className = "suspension-readout";
    p.setAttribute("aria-live", "polite");
    el.appendChild(p);
    return (result) => {
      p.replaceChildren("Natural frequencies (undamped): ");
      view.labels.forEach((label, i) => {
        if (i) p.append(", ");
        p.append(`${label} `, number(result.frequencies[i], view.digits[i], `mode-${i}`), " Hz");
      });
      if (!result.damping) return;
      // one ratio per mode beside its frequency; an overdamped mode gives two real poles
      // (each zeta = 1), and then the ratios are listed by |s| without mode names
      const named = result.damping.length === result.frequencies.length;
      p.append(named ? "; damping ratios ζ: " : "; damping ratios ζ (by |s|; a real pole: 1): ");
      result.damping.forEach((zeta, i) => {
        if (i) p.append(", ");
        if (named) p.append(`${view.labels[i]} `);
        p.append(number(zeta, view.damping.digits, `zeta-${i}`));
      });
    };
  },
  response(el, spec, view, { width, registry }) {
    const charts = view.outputs.map((o, r) =>
      makeChart(el, {
        legend: r === 0,
        title: o.title,
        xlabel: "frequency (Hz)",
        ylabel: o.label,
        logx: view.logx,
        logy: view.logy,
        width,
        registry,
        height: view.height || 200,
        series: [
          ...(view.reference ? [{ label: "default", stroke: REFERENCE, width: 3 }] : []),
          { label: "this design", stroke: COLOURS[0], width: 1.5 },
        ],
      }),
    );
    const x = Float64Array.from(view.frequencies);
    return (result, reference) => {
      charts.forEach((chart, r) => {
        const scale = view.outputs[r].scale || 1;
        const y = result.magnitude[r].map((v) => v * scale);
        const data = reference ? [x, reference.magnitude[r].map((v) => v * scale), y] : [x, y];
        chart.batch(() => chart.setData(data));
      });
    };
  },
  history(el, spec, view, { width, registry }) {
    const [t0, dt, count] = view.time;
    const t = Float64Array.from({ length: count }, (_, k) => t0 + k * dt);
    const charts = view.outputs.map((o, r) => o.hidden ? null :
      makeChart(el, {
        title: o.title,
        xlabel: "time (s)",
        ylabel: o.label,
        width,
        registry,
        height: view.height || 160,
        series: [{ label: o.title, stroke: COLOURS[r % COLOURS.length], width: 1 }],
      }),
    );
    return (result) => {
      charts.forEach((chart, r) => {
        if (!chart) return;
        const scale = view.outputs[r].scale || 1;
        chart.batch(() => chart.setData([t, result.histories[r].map((v) => v * scale)]));
      });
    };
  },
  rms(el, spec, view) {
    const table = document.createElement("table");
    table.className = "suspension-table";
    const caption = table.createCaption();
    caption.textContent = view.caption;
    const head = table.createTHead().insertRow();
    ["", ...view.outputs.map((o) => o.label)].forEach((text) => {
      const th = document.createElement("th");
      th.scope = "col";
      th.textContent = text;
      head.appendChild(th);
    });
    const body = table.createTBody();
    const rows = view.rows.map((row) => {
      const tr = body.insertRow();
      const th = document.createElement("th");
      th.scope = "row";
      th.textContent = row.label;
      tr.appendChild(th);
      return view.outputs.map(() => tr.insertCell());
    });
    const verdict = document.createElement("p");
    verdict.className = "suspension-readout";
    verdict.setAttribute("aria-live", "polite");
    el.append(table, verdict);
    return (result, reference, all) => {
      view.rows.forEach((row, i) => {
        const values = row.source === "steady" ? result.steady : all[row.view].window;
        view.outputs.forEach((o, r) => {
          const index = row.source === "steady" ? r : row.columns[r];
          rows[i][r].replaceChildren(
            number(values[index], o.digits, `${row.source}-${o.name}`, o.scale || 1));
        });
      });
      if (result.comfort) {
        verdict.replaceChildren(`${view.comfort_label}: `);
        const strong = document.createElement("strong");
        strong.className = "suspension-comfort";
        strong.textContent = result.comfort.join(" / ");
        verdict.append(strong, ` (${view.comfort_source})`);
      }
    };
  },
};

const STAR = (ctx, x, y, r) => {
  ctx.beginPath();
  for (let k = 0; k < 10; k++) {
    const radius = k % 2 ? r * 0.45 : r;
    const angle = -Math.PI / 2 + (k * Math.PI) / 5;
    ctx.lineTo(x + radius * Math.cos(angle), y + radius * Math.sin(angle));
  }
  ctx.closePath();
  ctx.fill();
};

DRAW.front = (el, spec, view, { width, registry, select }) => {
  const [x0, y0] = view.default;
  const padded = (low, high) => {
    const span = high - low || Math.abs(high) || 1;
    return [low - 0.05 * span, high + 0.05 * span];
  };
  let selected = 0;
  const x = Float64Array.from(view.x);
  const y = Float64Array.from(view.y);
  const chart = new uPlot({
    title: view.title,
    width,
    height: view.height || 280,
    scales: {
      x: { time: false, range: (u, low, high) => padded(Math.min(low, x0), Math.max(high, x0)) },
      y: { range: (u, low, high) => padded(Math.min(low, y0), Math.max(high, y0)) },
    },
    axes: [axis(view.xlabel, false, false), axis(view.ylabel)],
    legend: { show: false },
    cursor: { drag: { x: false, y: false }, points: { show: false } },
    series: [{}, { stroke: COLOURS[0], fill: COLOURS[0], paths: () => null,
                   points: { show: true, size: 5, fill: COLOURS[0] } }],
    hooks: {
      draw: [(u) => {
        const ctx = u.ctx;
        const px = (value) => u.valToPos(value, "x", true);
        const py = (value) => u.valToPos(value, "y", true);
        ctx.save();
        ctx.fillStyle = "#000";
        STAR(ctx, px(x0), py(y0), 9 * devicePixelRatio);
        ctx.strokeStyle = COLOURS[3];
        ctx.lineWidth = 2.5 * devicePixelRatio;
        ctx.beginPath();
        ctx.arc(px(x[selected]), py(y[selected]), 7 * devicePixelRatio, 0, 2 * Math.PI);
        ctx.stroke();
        ctx.restore();
      }],
    },
  }, [x, y], el);
  registry.push(chart);
  chart.over.addEventListener("click", () => {
    const { left, top } = chart.cursor;
    let best = 0;
    let distance = Infinity;
    for (let i = 0; i < x.length; i++) {
      const d = Math.hypot(chart.valToPos(x[i], "x") - left, chart.valToPos(y[i], "y") - top);
      if (d < distance) {
        distance = d;
        best = i;
      }
    }
    select(view.control, best);
  });
  const legend = document.createElement("p");
  legend.className = "suspension-note";
  legend.textContent = view.legend;
  el.appendChild(legend);
  return (result) => {
    selected = result.selected;
    chart.batch(() => chart.redraw(false));
  };
};

/**
 * Orthographic projection of points (rows [x, y, z], each axis scaled to [-1, 1] by `box`
 * [[low, high] per axis]) seen from `azimuth` about the vertical z axis and `elevation` above
 * the x-y plane (radians). Returns rows [right, up, depth] (depth: larger is nearer).
 */
export function project(points, box, azimuth, elevation) {
  const ca = Math.cos(azimuth);
  const sa = Math.sin(azimuth);
  const ce = Math.cos(elevation);
  const se = Math.sin(elevation);
  return points.map((point) => {
    const [x, y, z] = point.map((v, k) => (2 * (v - box[k][0])) / (box[k][1] - box[k][0] || 1) - 1);
    const right = ca * x - sa * y;
    const toward = sa * x + ca * y; // horizontal, away from the viewer
    return [right, ce * z - se * toward, se * z - ce * toward];
  });
}

DRAW.front3d = (el, spec, view, { width, select }) => {
  const wrapper = document.createElement("div");
  wrapper.className = "suspension-front3d";
  const caption = document.createElement("p");
  caption.className = "suspension-title suspension-view-title";
  caption.textContent = view.title;
  const canvas = document.createElement("canvas");
  const size = { width: Math.min(width, 560), height: view.height || 380 };
  const ratio = window.devicePixelRatio || 1;
  canvas.width = size.width * ratio;
  canvas.height = size.height * ratio;
  canvas.style.width = `${size.width}px`;
  canvas.style.height = `${size.height}px`;
  canvas.tabIndex = 0;
  canvas.setAttribute("role", "application");
  canvas.setAttribute("aria-roledescription", "rotatable 3-D scatter plot");
  canvas.setAttribute("aria-label", `${view.title}. ${view.keys}`);
  const readout = document.createElement("p");
  readout.className = "suspension-readout";
  readout.setAttribute("aria-live", "polite");
  const help = document.createElement("p");
  help.className = "suspension-note";
  help.textContent = `${view.legend} ${view.keys}`;
  wrapper.append(caption, canvas, help, readout);
  el.appendChild(wrapper);
  const points = view.points;
  const all = [...points, view.default];
  const box = [0, 1, 2].map((k) => {
    const values = all.map((p) => p[k]);
    const low = Math.min(...values);
    const high = Math.max(...values);
    const pad = 0.05 * (high - low || Math.abs(high) || 1);
    return [low - pad, high + pad];
  });
  const state = { azimuth: view.azimuth, elevation: view.elevation, selected: 0, screen: [] };
  wrapper.suspension = state; // for the tests
  const STEP = (5 * Math.PI) / 180;
  const clampElevation = (e) => Math.max(-Math.PI / 2, Math.min(Math.PI / 2, e));
  const ctx = canvas.getContext("2d");
  const toScreen = ([right, up]) => {
    const scale = 0.27 * Math.min(size.width, size.height); // the box's diagonal fits: sqrt 3
    return [size.width / 2 + scale * right, size.height / 2 - scale * up];
  };
  const draw = () => {
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    ctx.clearRect(0, 0, size.width, size.height);
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, size.width, size.height);
    ctx.font = FONT;
    // the box's edges, and the three axes from the low corner with their labels and ranges
    const corners = [];
    for (let c = 0; c < 8; c++) corners.push([0, 1, 2].map((k) => box[k][(c >> k) & 1]));
    const projected = project(corners, box, state.azimuth, state.elevation).map(toScreen);
    ctx.strokeStyle = "#ccc";
    ctx.lineWidth = 1;
    for (let c = 0; c < 8; c++) {
      for (let k = 0; k < 3; k++) {
        const d = c | (1 << k);
        if (d === c) continue;
        ctx.beginPath();
        ctx.moveTo(...projected[c]);
        ctx.lineTo(...projected[d]);
        ctx.stroke();
      }
    }
    ctx.strokeStyle = "#000";
    ctx.fillStyle = "#000";
    view.axes.forEach((label, k) => {
      const end = projected[1 << k];
      ctx.beginPath();
      ctx.moveTo(...projected[0]);
      ctx.lineTo(...end);
      ctx.stroke();
      const text = `${label} (${format(box[k][0], view.digits[k])} to ` +
        `${format(box[k][1], view.digits[k])} ${view.units[k]})`;
      // beyond the axis' far end, clamped into the canvas
      const along = [end[0] - projected[0][0], end[1] - projected[0][1]];
      const length = Math.hypot(...along) || 1;
      const textWidth = ctx.measureText(text).width;
      const tip = [end[0] + (12 * along[0]) / length, end[1] + (12 * along[1]) / length];
      let lx = along[0] < 0 ? tip[0] - textWidth : along[0] > 0.3 * length ? tip[0]
        : tip[0] - textWidth / 2;
      const ly = Math.max(14, Math.min(size.height - 6, tip[1] + 4));
      lx = Math.max(4, Math.min(size.width - 4 - textWidth, lx));
      ctx.textAlign = "left";
      ctx.fillText(text, lx, ly);
    });
    // the designs, far to near
    const seen = project(points, box, state.azimuth, state.elevation);
    state.screen = seen.map(toScreen);
    const order = seen.map((p, i) => i).sort((i, j) => seen[i][2] - seen[j][2]);
    for (const i of order) {
      const [x, y] = state.screen[i];
      const near = (seen[i][2] + 1.8) / 3.6; // lighter far away
      ctx.fillStyle = COLOURS[0];
      ctx.globalAlpha = 0.45 + 0.55 * Math.max(0, Math.min(1, near));
      ctx.beginPath();
      ctx.arc(x, y, 3.5, 0, 2 * Math.PI);
      ctx.fill();
    }
    ctx.globalAlpha = 1;
    const [sx, sy] = toScreen(project([view.default], box, state.azimuth, state.elevation)[0]);
    ctx.fillStyle = "#000";
    STAR(ctx, sx, sy, 9);
    const [cx, cy] = state.screen[state.selected];
    ctx.strokeStyle = COLOURS[3];
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    ctx.arc(cx, cy, 7, 0, 2 * Math.PI);
    ctx.stroke();
    const degrees = (a) => Math.round((a * 180) / Math.PI);
    const chosen = points[state.selected];
    readout.replaceChildren(`${view.readout} ${state.selected}: `);
    view.axes.forEach((label, k) => {
      if (k) readout.append(", ");
      readout.append(`${label} `, number(chosen[k], view.digits[k], `front3d-${k}`),
        ` ${view.units[k]}`);
    });
    readout.append(`; seen from azimuth ${degrees(state.azimuth)}°, elevation ` +
      `${degrees(state.elevation)}°.`);
  };
  const rotate = (dAzimuth, dElevation) => {
    state.azimuth += dAzimuth;
    state.elevation = clampElevation(state.elevation + dElevation);
    draw();
  };
  canvas.addEventListener("keydown", (event) => {
    const moves = { ArrowLeft: [-STEP, 0], ArrowRight: [STEP, 0], ArrowUp: [0, STEP],
      ArrowDown: [0, -STEP] };
    if (event.key in moves) {
      rotate(...moves[event.key]);
    } else if (event.key === "PageUp" || event.key === "PageDown") {
      const next = state.selected + (event.key === "PageUp" ? 1 : -1);
      if (next >= 0 && next < points.length) select(view.control, next);
    } else {
      return;
    }
    event.preventDefault();
  });
  let drag = null;
  canvas.addEventListener("pointerdown", (event) => {
    drag = { x: event.clientX, y: event.clientY, moved: 0 };
    canvas.setPointerCapture(event.pointerId);
  });
  canvas.addEventListener("pointermove", (event) => {
    if (!drag) return;
    const dx = event.clientX - drag.x;
    const dy = event.clientY - drag.y;
    drag.moved += Math.abs(dx) + Math.abs(dy);
    drag.x = event.clientX;
    drag.y = event.clientY;
    rotate(dx * 0.01, dy * 0.01);
  });
  canvas.addEventListener("pointerup", (event) => {
    const wasClick = drag && drag.moved < 4;
    drag = null;
    if (!wasClick) return;
    const bounds = canvas.getBoundingClientRect();
    const x = event.clientX - bounds.left;
    const y = event.clientY - bounds.top;
    let best = -1;
    let distance = 12; // pixels: a click farther from every design picks nothing
    state.screen.forEach(([px, py], i) => {
      const d = Math.hypot(px - x, py - y);
      if (d < distance) {
        distance = d;
        best = i;
      }
    });
    if (best >= 0) select(view.control, best);
  });
  return (result) => {
    state.selected = result.selected;
    draw();
  };
};

DRAW.profile = (el, spec, view, { width, registry }) => {
  const [x0, dx, count] = view.distance;
  const x = Float64Array.from({ length: count }, (_, k) => x0 + k * dx);
  let velocity = 1;
  const options = {
    width,
    height: view.height || 240,
    scales: { x: { time: false } },
    axes: [
      axis("distance x (m)", false, false),
      axis("height (mm)"),
      { ...axis("time at the front tyre (s)", false, false), side: 0, scale: "x",
        grid: { show: false },
        splits: (u, axisIndex, low, high) => {
          // round times: t = k step, at x = v t
          const span = (high - low) / velocity;
          const step = [0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50].find((s) => span / s <= 10) || 100;
          const out = [];
          for (let t = Math.ceil(low / velocity / step) * step; t * velocity <= high; t += step) {
            out.push(t * velocity);
          }
          return out;
        },
        values: (u, splits) => splits.map((s) => +(s / velocity).toFixed(2)) },
    ],
    legend: { show: false },
    cursor: { drag: { x: false, y: false }, points: { show: false } },
    series: [{}, { stroke: COLOURS[0], width: 0.8 }],
  };
  const chart = new uPlot(options, [x, new Float64Array(count)], el);
  registry.push(chart);
  const p = document.createElement("p");
  p.className = "suspension-readout";
  p.setAttribute("aria-live", "polite");
  el.insertBefore(p, chart.root);
  return (result, reference, all, design) => {
    velocity = result.velocity;
    chart.batch(() => {
      chart.setData([x, result.height.map((h) => 1000 * h)]);
      chart.redraw(false, true);
    });
    p.replaceChildren(`class ${design[view.scale_control]}: `, number(result.harmonics, 0, "harmonics"),
      " harmonics, RMS ", number(result.rms, 1, "rms", 1000), " mm; ",
      number(result.band[0], 2, "band-low"), "-", number(result.band[1], 1, "band-high"),
      ` Hz at ${format(result.velocity, 0)} m/s`);
  };
};

DRAW.lookup = (el, spec, view, { width, registry }) => {
  const chart = makeChart(el, {
    title: view.title, xlabel: view.xlabel, ylabel: view.ylabel, width, registry,
    height: view.height || 200,
    series: [{ label: view.title, stroke: view.colour || COLOURS[0], width: 1.5,
               paths: uPlot.paths.stepped({ align: 1 }) }],
  });
  const p = document.createElement("p");
  p.className = "suspension-readout";
  p.setAttribute("aria-live", "polite");
  el.appendChild(p);
  const x = Float64Array.from(view.x);
  return (result) => {
    chart.batch(() => chart.setData([x, Float64Array.from(result.y)]));
    p.replaceChildren(`${view.title}: `);
    result.readout.forEach(([label, value, digits, unit], i) => {
      if (i) p.append(", ");
      p.append(`${label} `, number(value, digits, `${view.key}-${i}`), unit ? ` ${unit}` : "");
    });
  };
};

DRAW.design = (el, spec, view) => {
  const p = document.createElement("p");
  p.className = "suspension-readout";
  p.setAttribute("aria-live", "polite");
  el.appendChild(p);
  return (result) => {
    p.replaceChildren(`${view.label}: `);
    view.parameters.forEach((parameter, i) => {
      if (i) p.append(", ");
      p.append(`${parameter.label} = `,
        number(result.values[i], parameter.digits || 0, `design-${parameter.name}`),
        ` ${parameter.unit}`);
    });
  };
};

function controlElement(control, design, onChange) {
  const wrapper = document.createElement("div");
  wrapper.className = "suspension-control";
  const id = `suspension-${Math.random().toString(36).slice(2)}`;
  const label = document.createElement("label");
  label.htmlFor = id;
  label.textContent = control.label;
  wrapper.appendChild(label);
  let input;
  const shown = document.createElement("output");
  shown.htmlFor = id;
  if (control.options) {
    input = document.createElement("select");
    for (const option of control.options) {
      const element = document.createElement("option");
      element.value = option;
      element.textContent = option;
      input.appendChild(element);
    }
    input.value = design[control.name];
  } else {
    input = document.createElement("input");
    input.type = "range";
    input.min = control.min;
    input.max = control.max;
    input.step = control.step;
    input.value = design[control.name];
  }
  input.id = id;
  input.name = control.name;
  const read = () => (control.options ? input.value : Number(input.value));
  const show = (value) => {
    const text = control.options
      ? ""
      : control.format
        ? control.format.replace("{}", format(control.scale ? value * control.scale : value,
          control.digits || 0))
        : format(value, control.digits || 0);
    shown.textContent = text;
    if (!control.options) input.setAttribute("aria-valuetext", `${text} ${control.unit || ""}`.trim());
  };
  input.addEventListener("input", () => {
    show(read());
    onChange(control.name, read());
  });
  wrapper.append(input, shown);
  show(design[control.name]);
  return {
    element: wrapper,
    set(value) {
      input.value = value;
      show(value);
    },
  };
}

function render({ model, el }) {
  const spec = model.get("spec");
  const root = document.createElement("div");
  root.className = "suspension-panel";
  root.setAttribute("role", "group");
  root.setAttribute("aria-label", spec.title);
  el.appendChild(root);
  const heading = document.createElement("p");
  heading.className = "suspension-title";
  heading.textContent = spec.title;
  root.appendChild(heading);
  if (spec.note) {
    const note = document.createElement("p");
    note.className = "suspension-note";
    note.textContent = spec.note;
    root.appendChild(note);
  }
  let design = { ...model.get("design") };
  const controlBox = document.createElement("div");
  controlBox.className = "suspension-controls";
  root.appendChild(controlBox);
  const controls = {};
  const state = { spec, timings: [], result: null, updates: 0, charts: [] };
  root.suspension = state; // for the tests and the benchmark
  const update = () => {
    const start = performance.now();
    const result = computePanel(spec, design);
    result.views.forEach((viewResult, i) =>
      updaters[i](viewResult, reference && reference.views[i], result.views, design));
    const readout = {};
    spec.views.forEach((view, i) => {
      const r = result.views[i];
      if (view.type === "modes") {
        readout.natural_frequencies = r.frequencies;
        if (r.damping) readout.damping_ratios = r.damping;
      }
      if (view.type === "rms") {
        readout.rms = Object.fromEntries(view.outputs.map((o, k) => [o.name, r.steady[k]]));
        if (r.comfort) readout.comfort = r.comfort;
      }
    });
    state.timings.push(performance.now() - start);
    state.result = result;
    state.updates += 1;
    root.dataset.updates = String(state.updates);
    model.set("readout", readout);
    model.save_changes();
  };
  const onChange = (name, value) => {
    design = { ...design, [name]: value };
    model.set("design", design);
    model.save_changes();
    update();
  };
  for (const control of spec.controls) {
    controls[control.name] = controlElement(control, design, onChange);
    controlBox.appendChild(controls[control.name].element);
  }
  const width = chartWidth(el);
  const views = document.createElement("div");
  views.className = "suspension-views";
  root.appendChild(views);
  const select = (name, value) => {
    controls[name].set(value);
    onChange(name, value);
  };
  const context = { width, registry: state.charts, select };
  const updaters = spec.views.map((view) => DRAW[view.type](views, spec, view, context));
  const reference = spec.reference ? computePanel(spec, spec.reference) : null;
  update();
  const fromPython = () => {
    const incoming = model.get("design");
    if (JSON.stringify(incoming) === JSON.stringify(design)) return;
    design = { ...incoming };
    for (const [name, control] of Object.entries(controls)) control.set(design[name]);
    update();
  };
  model.on("change:design", fromPython);
  return () => model.off("change:design", fromPython);
}

export default { render };
