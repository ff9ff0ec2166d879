# The built-in 'office' world of fednav (also compiled into the program: `--world office`).
# 36 m x 22 m floor, 3 m ceiling. South half: open-plan office (desks along the south wall,
# shelves on the brick west wall, pillars, posters). Middle: a 32 m corridor whose stretch
# x = 10..24.5 m is deliberately featureless (plain white walls, plain vinyl floor, no doors).
# North half: four rooms with open doors (one door leaf of glass). The east wall is a long
# untextured white wall. A glass partition in the corridor's south wall looks onto the open-plan area.
# Units: metres, degrees. World frame: x east, y north, z up; floor at z = 0.
name: office
materials:
  - {name: white, texture: plain, albedo: 0.85, reflectivity: 0.80}
  - {name: ceiling, texture: plain, albedo: 0.90, reflectivity: 0.80}
  - {name: brick, texture: brick, albedo: 0.45, reflectivity: 0.40}
  - {name: wood, texture: wood, albedo: 0.50, reflectivity: 0.50}
  - {name: carpet, texture: carpet, albedo: 0.35, reflectivity: 0.30}
  - {name: vinyl, texture: plain, albedo: 0.60, reflectivity: 0.50}
  - {name: poster, texture: poster, albedo: 0.60, reflectivity: 0.60}
  - {name: concrete, texture: concrete, albedo: 0.60, reflectivity: 0.50}
  - {name: books, texture: poster, albedo: 0.45, reflectivity: 0.45}
  - {name: glass, texture: plain, albedo: 0.30, reflectivity: 0.10, glass: true}
floor: {min: [0, 0], max: [36, 22], material: carpet}
ceiling: {height: 3.0, material: ceiling}
objects:
  # Outer walls: brick on the west, long plain white walls elsewhere.
  - {type: wall, from: [0, 0.1], to: [36, 0.1], thickness: 0.2, material: white}
  - {type: wall, from: [0.1, 0.2], to: [0.1, 21.8], thickness: 0.2, material: brick}
  - {type: wall, from: [0, 21.9], to: [36, 21.9], thickness: 0.2, material: white}
  - {type: wall, from: [35.9, 0.2], to: [35.9, 21.8], thickness: 0.2, material: white}
  # Corridor y = 10..12.5 m. South wall with two wide openings to the open-plan area and a glass
  # partition (x = 6.6..8.4 m).
  - {type: wall, from: [0.2, 10], to: [2.5, 10], thickness: 0.15, material: white}
  - {type: wall, from: [4.5, 10], to: [6.6, 10], thickness: 0.15, material: white}
  - {type: wall, from: [6.6, 10], to: [8.4, 10], thickness: 0.02, material: glass}
  - {type: wall, from: [8.4, 10], to: [30.5, 10], thickness: 0.15, material: white}
  - {type: wall, from: [32.5, 10], to: [35.8, 10], thickness: 0.15, material: white}
  # North corridor wall with the doors of the four rooms (1 m gaps).
  - {type: wall, from: [0.2, 12.5], to: [3, 12.5], thickness: 0.15, material: white}
  - {type: wall, from: [4, 12.5], to: [9, 12.5], thickness: 0.15, material: white}
  - {type: wall, from: [10, 12.5], to: [24.5, 12.5], thickness: 0.15, material: white}
  - {type: wall, from: [25.5, 12.5], to: [31, 12.5], thickness: 0.15, material: white}
  - {type: wall, from: [32, 12.5], to: [35.8, 12.5], thickness: 0.15, material: white}
  # Featureless stretch: plain vinyl over the carpet from x = 10 to 24.5 m.
  - {type: box, center: [17.25, 11.25, 0.0025], size: [14.5, 2.35, 0.005], material: vinyl}
  # Room walls and open door leaves (the one at x = 25.45 m of glass).
  - {type: wall, from: [8, 12.6], to: [8, 21.8], thickness: 0.15, material: white}
  - {type: wall, from: [16, 12.6], to: [16, 21.8], thickness: 0.15, material: brick}
  - {type: wall, from: [26, 12.6], to: [26, 21.8], thickness: 0.15, material: white}
  - {type: wall, from: [3.95, 12.6], to: [3.95, 13.5], thickness: 0.04, height: 2.1, material: wood}
  - {type: wall, from: [9.95, 12.6], to: [9.95, 13.5], thickness: 0.04, height: 2.1, material: wood}
  - {type: wall, from: [25.45, 12.6], to: [25.45, 13.5], thickness: 0.04, height: 2.1, material: glass}
  - {type: wall, from: [31.95, 12.6], to: [31.95, 13.5], thickness: 0.04, height: 2.1, material: wood}
  # Rooms: desks, a meeting table, shelves, posters.
  - {type: desk, center: [4, 18], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [2, 15.5], size: [1.6, 0.8], height: 0.75, yaw_deg: 90, material: wood}
  - {type: box, center: [7.6, 17, 1.0], size: [0.5, 2.4, 2.0], material: books}
  - {type: desk, center: [12, 17], size: [3.0, 1.2], height: 0.75, material: wood}
  - {type: box, center: [12, 21.79, 1.5], size: [1.2, 0.02, 0.9], material: poster}
  - {type: box, center: [9.5, 21.79, 1.5], size: [0.8, 0.02, 1.1], material: poster}
  - {type: desk, center: [19, 16], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [22, 16], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [20.5, 19.5], size: [1.6, 0.8], height: 0.75, yaw_deg: 180, material: wood}
  - {type: box, center: [25.55, 18, 1.0], size: [0.4, 3.0, 2.0], material: books}
  - {type: desk, center: [29, 17], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [33, 17], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: box, center: [30, 21.79, 1.4], size: [1.0, 0.02, 1.4], material: poster}
  # Open-plan area y = 0.2..9.9 m: a row of desks along the south wall ...
  - {type: desk, center: [2.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [4.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [6.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [8.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [10.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [12.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [14.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [16.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [18.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [20.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [22.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [24.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  # ... shelves on the brick west wall, pillars, plant pots, and posters.
  - {type: box, center: [0.45, 3, 1.0], size: [0.5, 1.8, 2.0], material: books}
  - {type: box, center: [0.45, 5, 1.0], size: [0.5, 1.8, 2.0], material: books}
  - {type: box, center: [0.45, 7, 1.0], size: [0.5, 1.8, 2.0], material: books}
  - {type: cylinder, center: [8, 3.2], radius: 0.3, material: concrete}
  - {type: cylinder, center: [16, 3.2], radius: 0.3, material: concrete}
  - {type: cylinder, center: [24, 3.2], radius: 0.3, material: concrete}
  - {type: cylinder, center: [12, 7.5], radius: 0.3, material: concrete}
  - {type: cylinder, center: [20, 7.5], radius: 0.3, material: concrete}
  - {type: cylinder, center: [30, 1.0], radius: 0.25, height: 0.8, material: wood}
  - {type: cylinder, center: [35.3, 9.3], radius: 0.25, height: 0.8, material: wood}
  - {type: box, center: [6, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [9, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [13, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [17, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [21, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [25, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [28, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [4, 0.21, 1.7], size: [1.2, 0.02, 0.9], material: poster}
  - {type: box, center: [10, 0.21, 1.7], size: [1.2, 0.02, 0.9], material: poster}
  - {type: box, center: [16, 0.21, 1.7], size: [1.2, 0.02, 0.9], material: poster}
  - {type: box, center: [22, 0.21, 1.7], size: [1.2, 0.02, 0.9], material: poster}
