# A 6 m x 4 m x 3 m empty box room, used by the tests (known planes x = 0, 6; y = 0, 4; z = 0, 3).
name: box_room
materials:
  - {name: white, texture: plain, albedo: 0.85, reflectivity: 0.8}
  - {name: poster, texture: poster, albedo: 0.6, reflectivity: 0.6}
floor: {min: [-1, -1], max: [7, 5], material: white}
ceiling: {height: 3.0, material: white}
objects:
  # Walls 1 m thick outside the room, so their inner faces are exactly the planes above.
  - {type: wall, from: [-1, -0.5], to: [7, -0.5], thickness: 1.0, material: white}
  - {type: wall, from: [-1, 4.5], to: [7, 4.5], thickness: 1.0, material: white}
  - {type: wall, from: [-0.5, 0], to: [-0.5, 4], thickness: 1.0, material: poster}
  - {type: wall, from: [6.5, 0], to: [6.5, 4], thickness: 1.0, material: poster}
