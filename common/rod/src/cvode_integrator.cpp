#include "ftwire/rod/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "ftwire/geometry/se3.hpp"

namespace ftwire::rod {

struct CvodeIntegrator::Impl {
  RodCoefficients rc;
  bool variational = false;
  int n = 0;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  std::string error;

  static int rhs(sunrealtype /*t*/, N_Vector yv, N_Vector ydot, void* user) {
    const auto* self = static_cast<const Impl*>(user);
    const double* y = N_VGetArrayPointer(yv);
    double* d = N_VGetArrayPointer(ydot);
    const Eigen::Map<const Mat3> R(y);
    const Eigen::Map<const Vec6> mu(y + 12);
    const Vec3 u = curvature(self->rc, mu);
    Eigen::Map<Mat3> dR(d);
    dR = R * skew(u);
    Eigen::Map<Vec3>(d + 9) = R.col(0);
    Vec6 dmu = mu_dot(self->rc, mu);
    const Vec3 wb = R.transpose() * self->rc.w;
    const int e = self->variational ? 90 : 18;  // energy slot
    d[e] = energy_density(self->rc, mu) - self->rc.w.dot(Eigen::Map<const Vec3>(y + 9));
    if (self->variational) {
      const Eigen::Map<const Mat6> M(y + 18);
      const Eigen::Map<const Mat6> J(y + 54);
      Mat6 dM;
      Mat6 dJ;
      variational_dot(self->rc, mu, M, J, dM, dJ);
      if (self->rc.loaded()) add_load(wb, J, dmu, dM);
      Eigen::Map<Mat6>(d + 18) = dM;
      Eigen::Map<Mat6>(d + 54) = dJ;
    } else if (self->rc.loaded()) {
      dmu.tail<3>() -= wb;
    }
    Eigen::Map<Vec6>(d + 12) = dmu;
    return 0;
  }

  void pack(const RodState& s) {
    double* y0 = N_VGetArrayPointer(y);
    Eigen::Map<Mat3> R0(y0);
    R0 = s.R;
    Eigen::Map<Vec3>(y0 + 9) = s.p;
    Eigen::Map<Vec6>(y0 + 12) = s.mu;
    if (variational) {
      Eigen::Map<Mat6>(y0 + 18) = s.M;
      Eigen::Map<Mat6>(y0 + 54) = s.J;
    }
    y0[n - 1] = s.energy;
  }
  void unpack(double t, RodState& s) const {
    const double* y0 = N_VGetArrayPointer(y);
    s.t = t;
    s.R = geometry::orthonormalize(Eigen::Map<const Mat3>(y0));
    s.p = Eigen::Map<const Vec3>(y0 + 9);
    s.mu = Eigen::Map<const Vec6>(y0 + 12);
    if (variational) {
      s.M = Eigen::Map<const Mat6>(y0 + 18);
      s.J = Eigen::Map<const Mat6>(y0 + 54);
    }
    s.energy = y0[n - 1];
  }
};

CvodeIntegrator::CvodeIntegrator(const WireParams& p, const RodState& s0, bool variational, double rtol,
                                 double atol, const Vec3& load)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.rc = RodCoefficients::from(p, load);
  m.variational = variational;
  m.n = variational ? 91 : 19;  // + energy
  if (SUNContext_Create(nullptr, &m.ctx) != 0) {
    m.error = "SUNContext_Create failed";
    return;
  }
  m.y = N_VNew_Serial(m.n, m.ctx);
  m.abstol = N_VNew_Serial(m.n, m.ctx);
  m.pack(s0);
  // Natural scales: wrench s_a = (c2/L, c2/L²), twist s_b = (1 rad, L).
  const double L = p.L;
  const double c2 = p.c(1);
  double sa[6];
  double sb[6];
  for (int i = 0; i < 3; ++i) {
    sa[i] = c2 / L;
    sa[i + 3] = c2 / (L * L);
    sb[i] = 1.0;
    sb[i + 3] = L;
  }
  double* tol = N_VGetArrayPointer(m.abstol);
  for (int i = 0; i < 9; ++i) tol[i] = atol;
  for (int i = 9; i < 12; ++i) tol[i] = atol * L;
  for (int i = 0; i < 6; ++i) tol[12 + i] = atol * sa[i];
  tol[m.n - 1] = atol * c2 / L;  // energy, J
  if (variational) {
    for (int j = 0; j < 6; ++j) {
      for (int i = 0; i < 6; ++i) {
        tol[18 + 6 * j + i] = atol * sa[i] / sa[j];
        tol[54 + 6 * j + i] = atol * sb[i] / sa[j];
      }
    }
  }
  m.mem = CVodeCreate(CV_ADAMS, m.ctx);
  if (m.mem == nullptr || CVodeInit(m.mem, &Impl::rhs, s0.t, m.y) != CV_SUCCESS ||
      CVodeSVtolerances(m.mem, rtol, m.abstol) != CV_SUCCESS || CVodeSetUserData(m.mem, &m) != CV_SUCCESS) {
    m.error = "CVODE initialisation failed";
    return;
  }
  m.nls = SUNNonlinSol_FixedPoint(m.y, 0, m.ctx);
  CVodeSetNonlinearSolver(m.mem, m.nls);
  CVodeSetMaxNumSteps(m.mem, 200000);
}

CvodeIntegrator::~CvodeIntegrator() {
  Impl& m = *impl_;
  if (m.mem != nullptr) CVodeFree(&m.mem);
  if (m.nls != nullptr) SUNNonlinSolFree(m.nls);
  if (m.y != nullptr) N_VDestroy(m.y);
  if (m.abstol != nullptr) N_VDestroy(m.abstol);
  if (m.ctx != nullptr) SUNContext_Free(&m.ctx);
}

bool CvodeIntegrator::advance_to(double t_out, RodState& s) {
  Impl& m = *impl_;
  if (!m.error.empty()) return false;
  sunrealtype tret = 0.0;
  const int flag = CVode(m.mem, t_out, m.y, &tret, CV_NORMAL);
  if (flag < 0) {
    m.error = "CVODE failed with flag " + std::to_string(flag) + " at t = " + std::to_string(tret);
    return false;
  }
  m.unpack(t_out, s);
  return true;
}

const std::string& CvodeIntegrator::error() const { return impl_->error; }

}  // namespace ftwire::rod
