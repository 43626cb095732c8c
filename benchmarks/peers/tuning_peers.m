% Scenario B tuned by Octave's fminsearch: the same loop arithmetic as sloop's
% kernel (ZOH plant from c2d, filtered-derivative PID with clamping
% anti-windup, 0..180 V drive, 100 Hz 1.5 um PWM, 20 ms at 100 kHz), the same
% scaled space (z = gain / upper), start, normalisation and tolerances.
% The loop saturates, so lsim (linear systems only) cannot simulate it; the
% plant is discretized by c2d and stepped in a script loop instead.
% Usage: octave --no-gui tuning_peers.m [tol_x tol_f]
1;
pkg load control;

function J = scenario_b_ise(g, P)
  kp = g(1); ki = g(2); kd = g(3);
  x = [0; 0]; integral = 0; filtered = 0; previous = 0; total = 0;
  for k = 0:P.steps - 1
    t = k * P.dt;
    periods = t * P.freq;
    if periods - floor(periods) < P.duty
      r = P.amp;
    else
      r = 0;
    end
    y = P.C * x;
    e = r - y;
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
    x = P.Ad * x + P.Bd * v;
  end
  J = total * P.dt;
  if ~isfinite(J)
    J = Inf;
  end
end

function J = counted_objective(z, upper, P, j0)
  global evaluations;
  evaluations = evaluations + 1;
  J = scenario_b_ise(min(max(z, 0), 1) .* upper, P) / j0;
end

args = argv();
tol_x = 1e-6; tol_f = 1e-8;
if numel(args) >= 2
  tol_x = str2double(args{1}); tol_f = str2double(args{2});
end
A = [0 1; -1.9512e7 -57018]; B = [0.00591; -333.55]; Cm = [1 0];
P.dt = 1e-5; P.steps = 2000; P.amp = 1.5e-6; P.freq = 100; P.duty = 0.5; P.tf = 5e-5;
P.T = 6.173e6; P.vmin = 0; P.vmax = 180; P.ulo = P.vmin / P.T; P.uhi = P.vmax / P.T;
sysd = c2d(ss(A, B, Cm, 0), P.dt, 'zoh');
[P.Ad, P.Bd, P.C] = ssdata(sysd);
upper = [20 2e4 1e-3]; start = [2 8 5];
z0 = min(max(start, 0), upper) ./ upper;

global evaluations; evaluations = 0;
t0 = tic; c0 = cputime;
j0 = scenario_b_ise(z0 .* upper, P);
counted = @(z) counted_objective(z, upper, P, j0);
[z, fz] = fminsearch(counted, z0, optimset('TolX', tol_x, 'TolFun', tol_f, 'MaxFunEvals', 20000, 'MaxIter', 100000));
wall = toc(t0); cpu = cputime - c0;
g = min(max(z, 0), 1) .* upper;
printf('peer=octave seconds=%.6f cpu_seconds=%.6f evaluations=%d kp=%.6g ki=%.6g kd=%.6g ise=%.6g start_ise=%.6g\n', ...
       wall, cpu, evaluations + 1, g(1), g(2), g(3), fz * j0, j0);
