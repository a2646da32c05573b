//! # Where cgar departs from the printed lecture, and why
//!
//! The lecture notes (*Einführung in die Computergrafik für Augmented Reality*) are cgar's
//! specification. Reading them formula by formula turned up eighteen slips (thirteen are the
//! course's own notes, the rest found while building cgar); this page records each and what cgar
//! does about it, so that the docs can cite a decision by number ("decision 5") and a reader
//! who has only this crate can check it. Where the printed text and a decision disagree, the
//! decision is what the code implements and the tests pin.
//!
//! 1. **The camera frame of Skript 3.2.2 mirrors the GPU camera.** With z = normalize(ref −
//!    eye), x = up × z, y = z × x the camera looks along +z and its x axis points to the viewer's
//!    *left*; the lecture's pixel x is `width − x` of the usual right-handed GPU camera (looking
//!    down −z, x right) for the same eye, ref and up. cgar implements the lecture pipeline
//!    exactly, stage by stage ([`crate::camera::lecture`]), next to the GPU pipeline the renderer
//!    uses ([`crate::camera::gpu`]), and tests the relation: a lecture pixel is the GPU pixel
//!    mirrored in both axes, `(width − x, height − y)` ([`crate::camera::bridge`]).
//! 2. **x = up × z is not normalised in 3.2.2.** It is unit length only when up ⟂ the view
//!    direction. cgar normalises it; a degenerate camera (eye = ref, or up parallel to the view
//!    direction) is an error.
//! 3. **Pixel origin.** The lecture puts pixel (0, 0) at the lower left, y up; images in memory
//!    (wgpu, `image`) start at the top left. Both are offered and named
//!    ([`crate::camera::lecture::flip_pixel_origin`]).
//! 4. **Depth to the unit cube (3.2.3, Übung 3.6)** is the lecture's linear map
//!    z″ = 2(z − near)/(far − near) − 1. A perspective matrix maps depth hyperbolically, and
//!    WebGPU's clip depth is 0..1. The lecture's map has its own name
//!    ([`crate::camera::lecture::unit_cube_depth`]); the renderer uses the GPU one.
//! 5. **Tracking exercise (3.3).** The initial guess is printed as eye = (4, 1), y_c = (1, −1);
//!    from there both marker corners lie *behind* the camera, while the lecture's own solution
//!    places the camera at eye = (1, 4). In the 2D camera of Übung 3.5 and 3.3, x_c is y_c turned
//!    clockwise, x_c = (y_c.y, −y_c.x) ("to the right"). cgar evaluates the exercise at
//!    eye = (1, 4); at eye = (4, 1) it reports that the marker is behind the camera, as an error.
//! 6. **Centre of mass (8.2)** is printed as Σ mᵢ rᵢ / n; it is Σ mᵢ rᵢ / Σ mᵢ.
//! 7. **Explicit Euler (8.1.3)** prints v(t + Δt) = v(t) + Δt·a(t) = Δt·F(t)/m; the last equality
//!    is a slip for v(t) + Δt·F(t)/m. The pseudo-code updates the position with the old velocity
//!    first (explicit Euler); symplectic (semi-implicit) Euler updates the velocity first. cgar
//!    offers both under their names.
//! 8. **Affine vs linear (2.1.4, 3.1.1).** The text says translations are not affine; they are
//!    affine but not linear. 2×2 and 3×3 matrices give linear maps, homogeneous matrices affine
//!    ones; the docs use these terms.
//! 9. **Transpose example (2.1.1)** has a typo in the input matrix (5, 5 where 5, 6 is meant).
//! 10. **Chapters 5 (lighting and textures) and 7 (data structures)** are headings plus
//!     references (Shannon's sampling theorem, Heckbert's survey of texture mapping). cgar covers
//!     them as the field does: Phong/Blinn-Phong shading, textures with nearest, bilinear and
//!     trilinear filtering and mipmaps (why: sampling), and geometric data structures (scene
//!     graph, bounding volumes, BVH).
//! 11. **The running camera example of 3.2** (printed eye = (2, 3, 0), ref = (5, 2, 0)). One
//!     sign slip: the text writes eye = (2, 3, 0), and 2, 3 in the last column of the matrix
//!     it inverts for V, but every number it prints follows from eye = (2, −3, 0): ref − eye =
//!     (3, 5, 0) gives z = (0.514, 0.857, 0), x = up × z = (−0.857, 0.514, 0), y = (0, 0, 1);
//!     V's translation −Rᵀ·eye = (3.258, 0, 1.543); p_world = (5, 4.414, 0) gives p_cam =
//!     (1.242, 0, 7.901), 8.0 from that eye as a rigid view must keep it; p_bild = (0.157, 0, 1)
//!     and the pixel (651.41, 384). cgar's example uses eye = (2, −3, 0) and shows each stage
//!     beside the printed value (they agree to the printed digits); the literal reading
//!     (2, 3, 0), whose point lies outside the 60° image, stays available as a second preset.
//!     (This replaces an earlier decision that called the printed stages inconsistent with
//!     their inputs.)
//! 12. **Übung 3.6 (y″ in the unit cube).** The printed solution maps the *unprojected* y = 3
//!     with the box formula (and writes z_MAX where y_MAX is meant), giving 0.6. The figure
//!     that would say where "y = −5/+5" bounds the view volume is missing, so two readings
//!     remain. At the far plane z_far = 5 (±1 on the near plane z_near = 1; the point (3, 3)
//!     lies on the frustum's upper boundary y = z): y′ = y·z_near/z = 1, z″ = 0 (the linear map
//!     of decision 4) and y″ = 2(y′ − y′_min)/(y′_max − y′_min) − 1 = 1.0, on the top clipping
//!     plane. On the image plane itself: y″ = y′/5 = 0.2. cgar's `y_unit_cube` is the far-plane
//!     reading (1.0) and shows the image-plane reading (0.2) and the printed 0.6 beside it, each
//!     named.
//! 13. **Übung 3.3 (Lösung 2).** The printed inverse T₁ = A⁻¹ = (1/14)·(4 2; 1 3) is wrong:
//!     A = (1/14)·(3 −2; 1 4) has det A = 1/14, so A⁻¹ = (4 2; −1 3). The basis vectors the
//!     solution then names, x₁ = (4, −1) and y₁ = (2, 3), are the columns of the correct inverse.
//! 14. **Lotta's fish and apples (2.1, 2.1.3).** The story says Lotta eats two apples for every
//!     fish (apple = 2·fish); the system printed beside it, fish − 2·apple = 0, says two fish
//!     per apple, and the printed answer (fish, apple) = (12, 6) solves the printed system. cgar's
//!     matrices scene sets up the system as printed and shows (12, 6), as the lecture does, and
//!     says that the story's reading, 2·fish − apple = 0, gives (6, 12).
//! 15. **"Komponentenweise" (2.1.2).** The text calls the matrix product componentwise; its own
//!     formula multiplies rows by columns, and so does cgar. The matrices scene and the
//!     exercise checker's solution for Übung 2.1 say so where A·B is shown.
//! 16. **Übung 7.2's n = (1, 1) is not a unit normal.** x·n − d is then √2 times the signed
//!     distance, not the Hesse normal form the section defines. The intersection point does not
//!     depend on the scale of n; where a distance is shown, cgar shows the printed formula's value
//!     and the one with n normalised, each named.
//! 17. **The springs of 8.1.4 have no damping.** Undamped springs under explicit Euler gain
//!     energy; cgar's cloth damps its springs by default, and its lecture preset is to show the
//!     script's own model beside it.
//! 18. **8.3 names [MKN⁺04]'s point-based elasticity** (phyxels: MLS displacement gradients,
//!     Green strain, Hooke stress). cgar-sim builds both: `deformable::phyxel` is that method
//!     (the app's lecture preset), shape matching (Müller et al. 2005), a different method, is
//!     the stable alternative beside it.
//!
//! The exercises, with these decisions applied, are tasks with answer keys in
//! [`crate::exercises`] (`cargo run -p cgar-math --example lecture -- check ID ANSWER…`), and
//! print as JSON from
//! `cargo run -p cgar-math --example lecture -- all`.
