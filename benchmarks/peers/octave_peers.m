% The Octave side of benchmarks/peers/run_peers.py (run that script, not this
% file): the same work as sloop's benchmarks, timed with Octave's own clocks.
% Every result is one line of key=value pairs starting with "peer=octave".
%
%   octave --no-gui -q octave_peers.m ise REPS
%       the ISE of the paper's loop (bench_ise.cpp): PI at 1 MHz, converter,
%       0..180 V, 100 Hz PWM, 20 000 steps; plant discretized by c2d (zoh)
%   octave --no-gui -q octave_peers.m tune REPS [kp ki kd]
%       scenario B (tune/scenario_b.hpp) tuned by fminsearch from (2, 8, 5)
%       or from the given start
%   octave --no-gui -q octave_peers.m eval kp ki kd [kp ki kd ...]
%       the scenario-B ISE at the given gains (each optimum, cross-checked)
%   octave --no-gui -q octave_peers.m ident DATA_DIR REPS
%       n4sid and moesp (SLICOT IB01AD/BD/CD) on the real data sets, time and fit
%
% The loops saturate, so lsim (linear systems only) cannot run them; the
% recursion is written out with scalars in the order sloop's kernel uses
% (x1' = a11*x1 + a12*x2 + b1*v), so that the answers can agree to rounding.
1;
pkg load control;

% One sampled loop: ZOH plant, PID with filtered derivative and clamping
% anti-windup, drive T*u clamped to [vmin, vmax], PWM reference; J = sum e^2 dt.
function J = loop_ise(g, P)
  kp = g(1); ki = g(2); kd = g(3);
  a11 = P.Ad(1, 1); a12 = P.Ad(1, 2); a21 = P.Ad(2, 1); a22 = P.Ad(2, 2);
  b1 = P.Bd(1); b2 = P.Bd(2);
  x1 = 0; x2 = 0; integral = 0; filtered = 0; previous = 0; total = 0;
  for k = 0:P.steps - 1
    periods = (k * P.dt) * P.freq;
    if periods - floor(periods) < P.duty
      r = P.amp;
    else
      r = 0;
    end
    e = r - x1;
    if ~isfinite(e)
      J = Inf; return;
    end
    d = (P.tf * filtered + kd * (e - previous)) / (P.tf + P.dt);
    u = kp * e + integral + d;
    push = ki * e;
    if ~((u > P.uhi && push > 0) || (u < P.ulo && push < 0))
      integral = integral + ki * P.dt * e;
    end
    filtered = d; previous = e;
    v = min(max(P.T * u, P.vmin), P.vmax);
    total = total + e * e;
    n1 = a11 * x1 + a12 * x2 + b1 * v;
    x2 = a21 * x1 + a22 * x2 + b2 * v;
    x1 = n1;
  end
  J = total * P.dt;
  if ~isfinite(J)
    J = Inf;
  end
end

function P = paper_loop(dt, steps, tf)
  A = [0 1; -1.9512e7 -57018]; B = [0.00591; -333.55];
  P.dt = dt; P.steps = steps; P.tf = tf;
  P.amp = 1.5e-6; P.freq = 100; P.duty = 0.5;
  P.T = 6.173e6; P.vmin = 0; P.vmax = 180; P.ulo = P.vmin / P.T; P.uhi = P.vmax / P.T;
  [P.Ad, P.Bd] = ssdata(c2d(ss(A, B, [1 0], 0), dt, 'zoh'));
end

function J = counted_objective(z, upper, P, j0)
  global evaluations;
  evaluations = evaluations + 1;
  J = loop_ise(min(max(z, 0), 1) .* upper, P) / j0;
end

function run_ise(reps)
  t = zeros(reps, 1); c = zeros(reps, 1);
  for r = 1:reps
    t0 = tic; c0 = cputime;
    P = paper_loop(1e-6, 20000, 1e-5);   % c2d inside the timed call, as in sloop::ise
    J = loop_ise([10.3147 6.0e3 0], P);
    t(r) = toc(t0); c(r) = cputime - c0;
  end
  printf('peer=octave case=ise reps=%d wall_s=%.9g cpu_s=%.9g J=%.17g\n', reps, median(t), median(c), J);
end

function run_tune(reps, start)
  global evaluations;
  P = paper_loop(1e-5, 2000, 5e-5);
  upper = [20 2e4 1e-3];
  z0 = min(max(start, 0), upper) ./ upper;
  o = optimset('TolX', 1e-6, 'TolFun', 1e-8, 'MaxFunEvals', 20000, 'MaxIter', 100000);
  t = zeros(reps, 1); c = zeros(reps, 1);
  for r = 1:reps
    evaluations = 0;
    t0 = tic; c0 = cputime;
    j0 = loop_ise(z0 .* upper, P);
    [z, fz] = fminsearch(@(z) counted_objective(z, upper, P, j0), z0, o);
    t(r) = toc(t0); c(r) = cputime - c0;
  end
  g = min(max(z, 0), 1) .* upper;
  printf('peer=octave case=tune reps=%d wall_s=%.9g cpu_s=%.9g evaluations=%d kp=%.17g ki=%.17g kd=%.17g ise=%.17g start_ise=%.17g\n', ...
         reps, median(t), median(c), evaluations + 1, g(1), g(2), g(3), fz * j0, j0);
end

function run_eval(gains)
  P = paper_loop(1e-5, 2000, 5e-5);
  for i = 1:3:numel(gains)
    g = gains(i:i + 2);
    printf('peer=octave case=eval kp=%.17g ki=%.17g kd=%.17g ise=%.17g\n', g(1), g(2), g(3), loop_ise(g, P));
  end
end

function run_ident(ddir, reps)
  % file, inputs, order, block rows (0: n4sid's default)
  cases = { 'slicot/ib01_example.csv', 1, 4, 15, 'ib01';
            'daisy/robot_arm.csv',     1, 4, 0,  'robot_arm';
            'daisy/cd_player_arm.csv', 2, 8, 0,  'cd_player' };
  for c = 1:rows(cases)
    file = fullfile(ddir, cases{c, 1});
    if ~exist(file, 'file')
      printf('peer=octave case=ident data=%s missing=1\n', cases{c, 5});
      continue;
    end
    d = dlmread(file, ',', 1, 0);
    m = cases{c, 2}; n = cases{c, 3}; s = cases{c, 4};
    u = d(:, 1:m); y = d(:, m + 1:end);
    dat = iddata(y, u, 1);
    for method = {'n4sid', 'moesp'}
      f = str2func(method{1});
      if s > 0
        call = @() f(dat, n, 's', s);
      else
        call = @() f(dat, n);
      end
      [sys, x0] = call();   % warm-up
      t = zeros(reps, 1); cp = zeros(reps, 1);
      for r = 1:reps
        t0 = tic; c0 = cputime;
        [sys, x0] = call();
        t(r) = toc(t0); cp(r) = cputime - c0;
      end
      yh = lsim(sys, u, [], x0);
      fit = 100 * (1 - sqrt(sum((y - yh) .^ 2)) ./ sqrt(sum((y - mean(y)) .^ 2)));
      printf('peer=octave case=ident method=%s data=%s order=%d reps=%d wall_s=%.9g cpu_s=%.9g fit=%s\n', method{1}, ...
             cases{c, 5}, n, reps, median(t), median(cp), ...
             strjoin(arrayfun(@(v) sprintf('%.6f', v), fit, 'UniformOutput', false), ','));
    end
  end
end

% margin() of the loops of benchmarks/frequency/bench_margins.cpp, timed
% over reps calls each (median CPU time per call over 5 rounds).
function run_margins(reps)
  A = [0 1; -1.9512e7 -57018]; B = [0.00591; -333.55]; C = [1 0];
  P = ss(A, B, C, 0); T = 6.173e6;
  w = [1e3 5e3 2e4]; z = [0.05 0.02 0.1];
  A6 = zeros(6); B6 = zeros(6, 1); C6 = zeros(1, 6);
  for i = 1:3
    r = 2 * i - 1;
    A6(r, r + 1) = 1; A6(r + 1, r) = -w(i)^2; A6(r + 1, r + 1) = -2 * z(i) * w(i);
    if i > 1
      A6(r + 1, r - 2) = w(i)^2;
    end
  end
  B6(2) = w(1)^2; C6(5) = 1;
  dt = 1e-5; zz = tf('z', dt); tfl = 5e-5;
  loops = {'paper_pi', T * (10.3147 + tf(6.0e3, [1 0])) * P;
           'paper_tuned_100khz', T * (4.5599 + 2.0e4 * dt / (zz - 1)) * c2d(P, dt, 'zoh');
           'resonant6', (0.3 + tf(150, [1 0])) * ss(A6, B6, C6, 0)};
  for k = 1:rows(loops)
    L = loops{k, 2};
    c = zeros(1, 5);
    for round = 1:5
      t0 = cputime();
      for rep = 1:reps
        [gm, pm, wpc, wgc] = margin(L);
      end
      c(round) = (cputime() - t0) / reps;
    end
    printf('peer=octave case=margins loop=%s reps=%d cpu_s=%.9g gm=%.17g pm=%.17g wpc=%.17g wgc=%.17g\n', ...
           loops{k, 1}, reps, median(c), gm, pm, wpc, wgc);
  end
end

args = argv();
switch args{1}
  case 'ise'
    run_ise(str2double(args{2}));
  case 'tune'
    start = [2 8 5];
    if numel(args) >= 5
      start = cellfun(@str2double, args(3:5))(:)';   % argv() is a column
    end
    run_tune(str2double(args{2}), start);
  case 'eval'
    run_eval(cellfun(@str2double, args(2:end)));
  case 'ident'
    run_ident(args{2}, str2double(args{3}));
  case 'margins'
    run_margins(str2double(args{2}));
  otherwise
    error('octave_peers.m: unknown mode %s', args{1});
end
